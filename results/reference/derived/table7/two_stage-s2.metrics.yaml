episodes: 20000
seed: 0
collisions:
  count: 3369
  of: 20000
  rate: 0.16845
  low: 0.16332681818998965
  high: 0.17370052091881324
coverage: 0.8242610390624951
tracking_success:
  count: 12722
  of: 20000
  rate: 0.6361
  low: 0.6294065876177429
  high: 0.6427411401677853
found:
  count: 19164
  of: 20000
  rate: 0.9582
  low: 0.955337244860521
  high: 0.9608867732976648
mean_steps_to_find: 222.60024003339595
reached_safely:
  count: 16081
  of: 20000
  rate: 0.80405
  low: 0.7984907587111298
  high: 0.8094924641631529
mean_steps_to_track: 285.8323487345314
reached_any:
  count: 18726
  of: 20000
  rate: 0.9363
  low: 0.9328308795344834
  high: 0.9396015498029596
mean_return: 0.0
mean_steps: 923.3907
