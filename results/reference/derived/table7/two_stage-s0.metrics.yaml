episodes: 20000
collisions:
  count: 3401
  of: 20000
  rate: 0.17005
  low: 0.1649069586428669
  high: 0.1753197659505565
coverage: 0.7974221953124973
tracking_success:
  count: 3759
  of: 20000
  rate: 0.18795
  low: 0.18259577162448873
  high: 0.19342407807812614
found:
  count: 18200
  of: 20000
  rate: 0.91
  low: 0.9059546606033478
  high: 0.9138878698306464
mean_steps_to_find: 199.6689010989011
reached:
  count: 17378
  of: 20000
  rate: 0.8689
  low: 0.8641515108905491
  high: 0.873506804907257
mean_steps_to_track: 319.31931177350674
mean_return: 0.0
mean_steps: 892.39755
