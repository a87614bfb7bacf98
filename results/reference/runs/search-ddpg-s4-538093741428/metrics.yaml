episodes: 10000
seed: 0
collisions:
  count: 880
  of: 10000
  rate: 0.088
  low: 0.08260454162074882
  high: 0.09371187303668868
coverage: 0.7475484062500002
tracking_success:
  count: 0
  of: 10000
  rate: 0.0
  low: 0.0
  high: 0.00038399837067659573
found:
  count: 8902
  of: 10000
  rate: 0.8902
  low: 0.8839218710670056
  high: 0.8961784566045183
mean_steps_to_find: 128.5552684789935
reached_safely:
  count: 197
  of: 10000
  rate: 0.0197
  low: 0.017155009930664444
  high: 0.02261385890420749
mean_steps_to_track: 245.96954314720813
reached_any:
  count: 208
  of: 10000
  rate: 0.0208
  low: 0.018181353731422857
  high: 0.02378667030703359
mean_return: 302.96007000000003
mean_steps: 477.1729
