episodes: 20000
seed: 0
collisions:
  count: 3088
  of: 20000
  rate: 0.1544
  low: 0.14945869803784956
  high: 0.15947403728412995
coverage: 0.6583954921875025
tracking_success:
  count: 8083
  of: 20000
  rate: 0.40415
  low: 0.3973680335150621
  high: 0.41096877979689317
found:
  count: 16988
  of: 20000
  rate: 0.8494
  low: 0.8443761208613167
  high: 0.8542896843426775
mean_steps_to_find: 292.20337885566283
reached_safely:
  count: 14762
  of: 20000
  rate: 0.7381
  low: 0.7319613071939447
  high: 0.7441472452361383
mean_steps_to_track: 356.7323533396559
reached_any:
  count: 16402
  of: 20000
  rate: 0.8201
  low: 0.8147153715202972
  high: 0.8253616869965846
mean_return: 0.0
mean_steps: 910.29535
