episodes: 20000
seed: 0
collisions:
  count: 1786
  of: 20000
  rate: 0.0893
  low: 0.08542619282974798
  high: 0.09333154558673637
coverage: 0.8250166796875008
tracking_success:
  count: 14494
  of: 20000
  rate: 0.7247
  low: 0.7184669417253752
  high: 0.7308467572710114
found:
  count: 19241
  of: 20000
  rate: 0.96205
  low: 0.959311916879658
  high: 0.9646106226008957
mean_steps_to_find: 207.98773452523258
reached_safely:
  count: 17814
  of: 20000
  rate: 0.8907
  low: 0.8863005046807466
  high: 0.8949494383450134
mean_steps_to_track: 265.80565847086564
reached_any:
  count: 19025
  of: 20000
  rate: 0.95125
  low: 0.9481778988123045
  high: 0.9541487886470611
mean_return: 0.0
mean_steps: 953.65645
