episodes: 20000
collisions:
  count: 6259
  of: 20000
  rate: 0.31295
  low: 0.3065600815743727
  high: 0.3194117591142161
coverage: 0.6566220859375032
tracking_success:
  count: 2691
  of: 20000
  rate: 0.13455
  low: 0.12989082307788963
  high: 0.1393495360755172
found:
  count: 18133
  of: 20000
  rate: 0.90665
  low: 0.9025396363256297
  high: 0.9106041807499403
mean_steps_to_find: 278.986378426074
reached:
  count: 16735
  of: 20000
  rate: 0.83675
  low: 0.8315632034711775
  high: 0.841807460245036
mean_steps_to_track: 349.0753510606513
mean_return: 0.0
mean_steps: 868.27495
