episodes: 20000
seed: 0
collisions:
  count: 2742
  of: 20000
  rate: 0.1371
  low: 0.13240278192187116
  high: 0.14193659784764956
coverage: 0.6661316874999997
tracking_success:
  count: 2093
  of: 20000
  rate: 0.10465
  low: 0.10048337140253662
  high: 0.10896847150702531
found:
  count: 18655
  of: 20000
  rate: 0.93275
  low: 0.9291951769501168
  high: 0.9361386158433245
mean_steps_to_find: 246.54119538997588
reached_safely:
  count: 14118
  of: 20000
  rate: 0.7059
  low: 0.699546249980376
  high: 0.7121746695717202
mean_steps_to_track: 387.06006516503754
reached_any:
  count: 15904
  of: 20000
  rate: 0.7952
  low: 0.7895506709753995
  high: 0.8007359509370763
mean_return: 0.0
mean_steps: 936.25215
