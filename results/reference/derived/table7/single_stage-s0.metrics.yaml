episodes: 2000
collisions:
  count: 103
  of: 2000
  rate: 0.0515
  low: 0.042644720050338814
  high: 0.062074871360945055
coverage: 0.512192031249999
tracking_success:
  count: 0
  of: 2000
  rate: 0.0
  low: 0.0
  high: 0.001917047281252934
found:
  count: 1722
  of: 2000
  rate: 0.861
  low: 0.8451451875937891
  high: 0.8754707042691462
mean_steps_to_find: 295.92566782810684
tracked:
  count: 65
  of: 2000
  rate: 0.0325
  low: 0.025580698826170273
  high: 0.04121174038180121
mean_steps_to_track: 550.7076923076924
mean_return: 0.0
mean_steps: 967.832
