episodes: 10000
seed: 0
collisions:
  count: 143
  of: 10000
  rate: 0.0143
  low: 0.012152533263456854
  high: 0.01682048275381839
coverage: 0.6473997343749986
tracking_success:
  count: 9833
  of: 10000
  rate: 0.9833
  low: 0.9805964537384424
  high: 0.9856323734364614
found:
  count: 9963
  of: 10000
  rate: 0.9963
  low: 0.9949044912550173
  high: 0.9973143519622489
mean_steps_to_find: 48.4984442437017
reached_safely:
  count: 9857
  of: 10000
  rate: 0.9857
  low: 0.9831795172461817
  high: 0.9878474667365431
mean_steps_to_track: 92.27198944912246
reached_any:
  count: 9927
  of: 10000
  rate: 0.9927
  low: 0.9908319591742815
  high: 0.9941896488312537
mean_return: 218.4263057465576
mean_steps: 495.6427
