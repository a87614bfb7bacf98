episodes: 2000
collisions:
  count: 477
  of: 2000
  rate: 0.2385
  low: 0.22033526587761323
  high: 0.257667349850482
coverage: 0.8131277343750017
tracking_success:
  count: 0
  of: 2000
  rate: 0.0
  low: 0.0
  high: 0.001917047281252934
found:
  count: 1819
  of: 2000
  rate: 0.9095
  low: 0.8961289468949059
  high: 0.9213009913817478
mean_steps_to_find: 198.68059373282023
tracked:
  count: 115
  of: 2000
  rate: 0.0575
  low: 0.04812031303342549
  high: 0.06857627381048334
mean_steps_to_track: 571.9043478260869
mean_return: 0.0
mean_steps: 862.5455
