episodes: 20000
seed: 0
collisions:
  count: 841
  of: 20000
  rate: 0.04205
  low: 0.039355265877011526
  high: 0.0449206199467747
coverage: 0.8391769921874819
tracking_success:
  count: 16823
  of: 20000
  rate: 0.84115
  low: 0.8360185702259203
  high: 0.8461504035729993
found:
  count: 17990
  of: 20000
  rate: 0.8995
  low: 0.8952560406406592
  high: 0.9035905225505131
mean_steps_to_find: 308.16147859922177
reached_safely:
  count: 17113
  of: 20000
  rate: 0.85565
  low: 0.8507110115790489
  high: 0.8604523931742439
mean_steps_to_track: 374.2638345117747
reached_any:
  count: 17324
  of: 20000
  rate: 0.8662
  low: 0.8614114716800735
  high: 0.8708478811124355
mean_return: 0.0
mean_steps: 972.84015
