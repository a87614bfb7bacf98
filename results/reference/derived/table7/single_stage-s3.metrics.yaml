episodes: 20000
seed: 0
collisions:
  count: 5678
  of: 20000
  rate: 0.2839
  low: 0.2776930748639246
  high: 0.29018992311952385
coverage: 0.6377857421874952
tracking_success:
  count: 6078
  of: 20000
  rate: 0.3039
  low: 0.2975638332568113
  high: 0.310311483284393
found:
  count: 17675
  of: 20000
  rate: 0.88375
  low: 0.8792339604948785
  high: 0.8881186518320614
mean_steps_to_find: 282.24441301272986
reached_safely:
  count: 11731
  of: 20000
  rate: 0.58655
  low: 0.5797091015225594
  high: 0.5933576570361289
mean_steps_to_track: 361.00085244224704
reached_any:
  count: 17069
  of: 20000
  rate: 0.85345
  low: 0.8484807830596995
  high: 0.8582834666522402
mean_return: 0.0
mean_steps: 882.65315
