episodes: 10000
seed: 0
collisions:
  count: 139
  of: 10000
  rate: 0.0139
  low: 0.011784873697881632
  high: 0.01638844951809015
coverage: 0.6402807187499994
tracking_success:
  count: 9822
  of: 10000
  rate: 0.9822
  low: 0.9794171849955371
  high: 0.9846124869757822
found:
  count: 9964
  of: 10000
  rate: 0.9964
  low: 0.9950203700563706
  high: 0.9973983963612215
mean_steps_to_find: 55.39522280208752
reached_safely:
  count: 9854
  of: 10000
  rate: 0.9854
  low: 0.9828557977417283
  high: 0.9875714166400189
mean_steps_to_track: 99.00071037142277
reached_any:
  count: 9923
  of: 10000
  rate: 0.9923
  low: 0.9903876592475034
  high: 0.9938342559567284
mean_return: 214.89742040909482
mean_steps: 495.8756
