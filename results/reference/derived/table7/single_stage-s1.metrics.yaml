episodes: 2000
collisions:
  count: 820
  of: 2000
  rate: 0.41
  low: 0.38863736521942305
  high: 0.43170770329120234
coverage: 0.5211707031249998
tracking_success:
  count: 0
  of: 2000
  rate: 0.0
  low: 0.0
  high: 0.001917047281252934
found:
  count: 1608
  of: 2000
  rate: 0.804
  low: 0.7860265415595997
  high: 0.8208078936933985
mean_steps_to_find: 271.931592039801
tracked:
  count: 26
  of: 2000
  rate: 0.013
  low: 0.008886895534737305
  high: 0.01898030851720305
mean_steps_to_track: 482.5769230769231
mean_return: 0.0
mean_steps: 773.5205
