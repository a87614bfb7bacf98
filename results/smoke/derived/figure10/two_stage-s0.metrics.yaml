episodes: 50
seed: 0
collisions:
  count: 50
  of: 50
  rate: 1.0
  low: 0.9286524008666414
  high: 1.0
coverage: 0.2899500000000001
tracking_success:
  count: 0
  of: 50
  rate: 0.0
  low: 0.0
  high: 0.07134759913335872
found:
  count: 8
  of: 50
  rate: 0.16
  low: 0.08337420678033404
  high: 0.2851421606303499
mean_steps_to_find: 83.25
reached_safely:
  count: 0
  of: 50
  rate: 0.0
  low: 0.0
  high: 0.07134759913335872
mean_steps_to_track: null
reached_any:
  count: 0
  of: 50
  rate: 0.0
  low: 0.0
  high: 0.07134759913335872
mean_return: 0.0
mean_steps: 114.02
