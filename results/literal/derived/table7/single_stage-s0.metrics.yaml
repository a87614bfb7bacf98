episodes: 20000
seed: 0
collisions:
  count: 1087
  of: 20000
  rate: 0.05435
  low: 0.05129277573486638
  high: 0.05757838600193967
coverage: 0.5073132812500002
tracking_success:
  count: 0
  of: 20000
  rate: 0.0
  low: 0.0
  high: 0.00019203605610462553
found:
  count: 17057
  of: 20000
  rate: 0.85285
  low: 0.847872604977555
  high: 0.857691875177652
mean_steps_to_find: 303.7151902444744
reached_safely:
  count: 621
  of: 20000
  rate: 0.03105
  low: 0.02873470979094758
  high: 0.03354540082607294
mean_steps_to_track: 539.1062801932367
reached_any:
  count: 655
  of: 20000
  rate: 0.03275
  low: 0.030371680745774544
  high: 0.03530777694865523
mean_return: 0.0
mean_steps: 966.5845
