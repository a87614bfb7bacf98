episodes: 20000
seed: 0
collisions:
  count: 4677
  of: 20000
  rate: 0.23385
  low: 0.2280352264633736
  high: 0.23976699432929088
coverage: 0.7206063046874969
tracking_success:
  count: 5808
  of: 20000
  rate: 0.2904
  low: 0.28414945784969936
  high: 0.2967310436650197
found:
  count: 18942
  of: 20000
  rate: 0.9471
  low: 0.9439111286633673
  high: 0.950117152695264
mean_steps_to_find: 246.6646077499736
reached_safely:
  count: 14258
  of: 20000
  rate: 0.7129
  low: 0.7065896354373339
  high: 0.7191285956099768
mean_steps_to_track: 327.21861411137604
reached_any:
  count: 17770
  of: 20000
  rate: 0.8885
  low: 0.8840630384297167
  high: 0.89278774955469
mean_return: 0.0
mean_steps: 893.5168
