episodes: 20000
collisions:
  count: 842
  of: 20000
  rate: 0.0421
  low: 0.03940367692770959
  high: 0.04497218969247102
coverage: 0.8521679843749642
tracking_success:
  count: 17445
  of: 20000
  rate: 0.87225
  low: 0.8675521038856854
  high: 0.8768049252705447
found:
  count: 18167
  of: 20000
  rate: 0.90835
  low: 0.9042724316252758
  high: 0.9122707325277034
mean_steps_to_find: 292.5104860461276
reached:
  count: 17826
  of: 20000
  rate: 0.8913
  low: 0.8869108178853228
  high: 0.8955388946971697
mean_steps_to_track: 338.8187478963312
mean_return: 0.0
mean_steps: 972.2328
