episodes: 20000
seed: 0
collisions:
  count: 855
  of: 20000
  rate: 0.04275
  low: 0.04003311708936671
  high: 0.045642499883940986
coverage: 0.8529152265624669
tracking_success:
  count: 17564
  of: 20000
  rate: 0.8782
  low: 0.8735945620751949
  high: 0.8826601818519674
found:
  count: 18167
  of: 20000
  rate: 0.90835
  low: 0.9042724316252758
  high: 0.9122707325277034
mean_steps_to_find: 292.5104860461276
reached_safely:
  count: 17706
  of: 20000
  rate: 0.8853
  low: 0.8808094978103476
  high: 0.8896425192048181
mean_steps_to_track: 329.3279114424489
reached_any:
  count: 17944
  of: 20000
  rate: 0.8972
  low: 0.8929144812575984
  high: 0.901332965299432
mean_return: 0.0
mean_steps: 971.9152
