episodes: 20000
seed: 0
collisions:
  count: 4353
  of: 20000
  rate: 0.21765
  low: 0.2119856072811425
  high: 0.22342283547973976
coverage: 0.7003705703124988
tracking_success:
  count: 6200
  of: 20000
  rate: 0.31
  low: 0.30362728692469015
  high: 0.3164456867766296
found:
  count: 18212
  of: 20000
  rate: 0.9106
  low: 0.9065664794091304
  high: 0.9144758205815964
mean_steps_to_find: 252.4588183615199
reached_safely:
  count: 13875
  of: 20000
  rate: 0.69375
  low: 0.6873251843165349
  high: 0.7001004017117245
mean_steps_to_track: 329.4043963963964
reached_any:
  count: 17415
  of: 20000
  rate: 0.87075
  low: 0.8660293232012096
  high: 0.8753282820631888
mean_return: 0.0
mean_steps: 904.32925
