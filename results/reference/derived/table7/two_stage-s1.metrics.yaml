episodes: 2000
collisions:
  count: 924
  of: 2000
  rate: 0.462
  low: 0.44024399279142934
  high: 0.4839017028019458
coverage: 0.689629765625002
tracking_success:
  count: 0
  of: 2000
  rate: 0.0
  low: 0.0
  high: 0.001917047281252934
found:
  count: 1619
  of: 2000
  rate: 0.8095
  low: 0.7917026214984505
  high: 0.8261107262344539
mean_steps_to_find: 191.2081531809759
tracked:
  count: 110
  of: 2000
  rate: 0.055
  low: 0.04583478836864504
  high: 0.06587138371167006
mean_steps_to_track: 491.9909090909091
mean_return: 0.0
mean_steps: 723.186
