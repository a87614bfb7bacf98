episodes: 20000
seed: 0
collisions:
  count: 8347
  of: 20000
  rate: 0.41735
  low: 0.4105323175569774
  high: 0.4241994260030967
coverage: 0.5091456484374975
tracking_success:
  count: 0
  of: 20000
  rate: 0.0
  low: 0.0
  high: 0.00019203605610462553
found:
  count: 15673
  of: 20000
  rate: 0.78365
  low: 0.7778892802731168
  high: 0.7893017776722551
mean_steps_to_find: 274.86773432016844
reached_safely:
  count: 185
  of: 20000
  rate: 0.00925
  low: 0.008014285330246963
  high: 0.010674198058819724
mean_steps_to_track: 574.2702702702703
reached_any:
  count: 283
  of: 20000
  rate: 0.01415
  low: 0.012603921177120551
  high: 0.01588268025859631
mean_return: 0.0
mean_steps: 765.6306
