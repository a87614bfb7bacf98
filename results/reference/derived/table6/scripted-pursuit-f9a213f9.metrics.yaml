episodes: 10000
seed: 0
collisions:
  count: 148
  of: 10000
  rate: 0.0148
  low: 0.01261275780745284
  high: 0.01735987421145173
coverage: 0.6020953906250024
tracking_success:
  count: 9816
  of: 10000
  rate: 0.9816
  low: 0.978775035329155
  high: 0.9840550974402092
found:
  count: 9968
  of: 10000
  rate: 0.9968
  low: 0.9954861730726873
  high: 0.9977322861462085
mean_steps_to_find: 82.857544141252
reached_safely:
  count: 9845
  of: 10000
  rate: 0.9845
  low: 0.9818861281043236
  high: 0.9867417774744909
mean_steps_to_track: 157.88156424581007
reached_any:
  count: 9911
  of: 10000
  rate: 0.9911
  low: 0.9890613556963914
  high: 0.99276148110393
mean_return: 3675.547124201182
mean_steps: 495.8482
