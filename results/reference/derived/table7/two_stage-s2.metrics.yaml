episodes: 2000
collisions:
  count: 164
  of: 2000
  rate: 0.082
  low: 0.07076181688143124
  high: 0.0948408346456962
coverage: 0.6443915625000007
tracking_success:
  count: 0
  of: 2000
  rate: 0.0
  low: 0.0
  high: 0.001917047281252934
found:
  count: 1789
  of: 2000
  rate: 0.8945
  low: 0.880272153863572
  high: 0.9072152958315192
mean_steps_to_find: 255.32755729457799
tracked:
  count: 125
  of: 2000
  rate: 0.0625
  low: 0.05270713160648804
  high: 0.07397028476460826
mean_steps_to_track: 475.752
mean_return: 0.0
mean_steps: 948.803
