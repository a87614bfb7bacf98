episodes: 20000
seed: 0
collisions:
  count: 2204
  of: 20000
  rate: 0.1102
  low: 0.10593482302748936
  high: 0.11461488828184982
coverage: 0.8347696250000001
tracking_success:
  count: 12110
  of: 20000
  rate: 0.6055
  low: 0.5987068519515908
  high: 0.6122526284405712
found:
  count: 19407
  of: 20000
  rate: 0.97035
  low: 0.9679073994330467
  high: 0.9726119522489758
mean_steps_to_find: 200.91255732467667
reached_safely:
  count: 17505
  of: 20000
  rate: 0.87525
  low: 0.8705982968095345
  high: 0.879757580130359
mean_steps_to_track: 269.2925449871465
reached_any:
  count: 19062
  of: 20000
  rate: 0.9531
  low: 0.9500818355141355
  high: 0.9559441414118223
mean_return: 0.0
mean_steps: 945.71175
