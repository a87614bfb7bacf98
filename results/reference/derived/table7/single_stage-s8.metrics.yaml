episodes: 20000
seed: 0
collisions:
  count: 3359
  of: 20000
  rate: 0.16795
  low: 0.16283305888809052
  high: 0.17319447225676848
coverage: 0.6963077890624978
tracking_success:
  count: 6365
  of: 20000
  rate: 0.31825
  low: 0.31182992825651557
  high: 0.3247398768498785
found:
  count: 18028
  of: 20000
  rate: 0.9014
  low: 0.8971908796862396
  high: 0.9054549537679195
mean_steps_to_find: 270.2597625915243
reached_safely:
  count: 14487
  of: 20000
  rate: 0.72435
  low: 0.7181145718991245
  high: 0.7304992615225013
mean_steps_to_track: 343.49064678677433
reached_any:
  count: 17498
  of: 20000
  rate: 0.8749
  low: 0.8702428636343814
  high: 0.8794131477307513
mean_return: 0.0
mean_steps: 932.4057
