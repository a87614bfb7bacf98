episodes: 20000
seed: 0
collisions:
  count: 5761
  of: 20000
  rate: 0.28805
  low: 0.28181504487641384
  high: 0.2943663592077689
coverage: 0.5372957187500014
tracking_success:
  count: 0
  of: 20000
  rate: 0.0
  low: 0.0
  high: 0.00019203605610462553
found:
  count: 16165
  of: 20000
  rate: 0.80825
  low: 0.8027350167568915
  high: 0.8136465930145199
mean_steps_to_find: 284.1686978038973
reached_safely:
  count: 397
  of: 20000
  rate: 0.01985
  low: 0.018007070160031162
  high: 0.021877342064646102
mean_steps_to_track: 531.0680100755668
reached_any:
  count: 494
  of: 20000
  rate: 0.0247
  low: 0.02263849458473031
  high: 0.026944054890202743
mean_return: 0.0
mean_steps: 828.83645
