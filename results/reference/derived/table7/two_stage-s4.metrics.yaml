episodes: 20000
seed: 0
collisions:
  count: 2196
  of: 20000
  rate: 0.1098
  low: 0.10554180663877363
  high: 0.11420805829941041
coverage: 0.8227902031249993
tracking_success:
  count: 12002
  of: 20000
  rate: 0.6001
  low: 0.5932921705340375
  high: 0.6068693838475303
found:
  count: 19304
  of: 20000
  rate: 0.9652
  low: 0.9625693517447984
  high: 0.9676519779086017
mean_steps_to_find: 209.81573767094903
reached_safely:
  count: 17428
  of: 20000
  rate: 0.8714
  low: 0.8666891693158724
  high: 0.875968186301653
mean_steps_to_track: 275.2864929997705
reached_any:
  count: 18862
  of: 20000
  rate: 0.9431
  low: 0.9398036233729674
  high: 0.9462261942741128
mean_return: 0.0
mean_steps: 944.80625
