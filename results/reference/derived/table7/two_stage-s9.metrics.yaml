episodes: 20000
seed: 0
collisions:
  count: 2828
  of: 20000
  rate: 0.1414
  low: 0.13663988086434714
  high: 0.14629784739509105
coverage: 0.832113968750001
tracking_success:
  count: 15843
  of: 20000
  rate: 0.79215
  low: 0.7864705904640547
  high: 0.7977172028683633
found:
  count: 19303
  of: 20000
  rate: 0.96515
  low: 0.9625176047279207
  high: 0.967603744129085
mean_steps_to_find: 208.9568460861006
reached_safely:
  count: 16876
  of: 20000
  rate: 0.8438
  low: 0.8387025755478554
  high: 0.8487653804599671
mean_steps_to_track: 276.42468594453663
reached_any:
  count: 19008
  of: 20000
  rate: 0.9504
  low: 0.9473035185874435
  high: 0.9533234953332174
mean_return: 0.0
mean_steps: 932.9881
