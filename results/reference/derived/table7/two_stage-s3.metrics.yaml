episodes: 20000
seed: 0
collisions:
  count: 2178
  of: 20000
  rate: 0.1089
  low: 0.10465758617602645
  high: 0.11329262442705858
coverage: 0.8115220703124937
tracking_success:
  count: 14175
  of: 20000
  rate: 0.70875
  low: 0.7024136953681641
  high: 0.7150061295784123
found:
  count: 19201
  of: 20000
  rate: 0.96005
  low: 0.957246298317318
  high: 0.9626770093074599
mean_steps_to_find: 225.11004635175252
reached_safely:
  count: 17197
  of: 20000
  rate: 0.85985
  low: 0.8549697990567786
  high: 0.8645919925936429
mean_steps_to_track: 282.6805256730825
reached_any:
  count: 18780
  of: 20000
  rate: 0.939
  low: 0.9355980553841331
  high: 0.942233336958607
mean_return: 0.0
mean_steps: 947.97005
