episodes: 20000
seed: 0
collisions:
  count: 2709
  of: 20000
  rate: 0.13545
  low: 0.1307773327777033
  high: 0.14026268071080253
coverage: 0.7548165546875023
tracking_success:
  count: 8822
  of: 20000
  rate: 0.4411
  low: 0.43423069114370266
  high: 0.4479919307037064
found:
  count: 18918
  of: 20000
  rate: 0.9459
  low: 0.942678381663012
  high: 0.9489503605821539
mean_steps_to_find: 241.33994079712443
reached_safely:
  count: 16249
  of: 20000
  rate: 0.81245
  low: 0.806980276181632
  high: 0.8177997204869081
mean_steps_to_track: 309.616099452274
reached_any:
  count: 18293
  of: 20000
  rate: 0.91465
  low: 0.9106976848372029
  high: 0.9184430596614693
mean_return: 0.0
mean_steps: 937.2367
