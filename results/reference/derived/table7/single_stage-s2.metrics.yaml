episodes: 20000
seed: 0
collisions:
  count: 3755
  of: 20000
  rate: 0.18775
  low: 0.18239802440575303
  high: 0.19322190211128426
coverage: 0.664654085937498
tracking_success:
  count: 785
  of: 20000
  rate: 0.03925
  low: 0.03664600954071699
  high: 0.04203095168498343
found:
  count: 18409
  of: 20000
  rate: 0.92045
  low: 0.9166185592504238
  high: 0.9241199576299978
mean_steps_to_find: 261.9349774566788
reached_safely:
  count: 13259
  of: 20000
  rate: 0.66295
  low: 0.6563680652397077
  high: 0.6694693502096078
mean_steps_to_track: 412.0723282298816
reached_any:
  count: 16499
  of: 20000
  rate: 0.82495
  low: 0.8196211626265877
  high: 0.8301540331405499
mean_return: 0.0
mean_steps: 924.88665
