episodes: 20000
seed: 0
collisions:
  count: 4701
  of: 20000
  rate: 0.23505
  low: 0.22922457505702443
  high: 0.2409771848491054
coverage: 0.8138262578124976
tracking_success:
  count: 1
  of: 20000
  rate: 0.00005
  low: 8.826282272974824e-6
  high: 0.0002831905702260402
found:
  count: 18200
  of: 20000
  rate: 0.91
  low: 0.9059546606033478
  high: 0.9138878698306464
mean_steps_to_find: 199.6689010989011
reached_safely:
  count: 1009
  of: 20000
  rate: 0.05045
  low: 0.04750204221284436
  high: 0.053570617405199306
mean_steps_to_track: 519.1724479682854
reached_any:
  count: 1135
  of: 20000
  rate: 0.05675
  low: 0.05362781153485048
  high: 0.06004242842888627
mean_return: 0.0
mean_steps: 863.28795
