episodes: 10000
seed: 0
collisions:
  count: 404
  of: 10000
  rate: 0.0404
  low: 0.03671411143577194
  high: 0.04443885986655398
coverage: 0.8639259374999987
tracking_success:
  count: 0
  of: 10000
  rate: 0.0
  low: 0.0
  high: 0.00038399837067659573
found:
  count: 7867
  of: 10000
  rate: 0.7867
  low: 0.7785619414766013
  high: 0.7946178738576527
mean_steps_to_find: 155.29528409813145
reached_safely:
  count: 210
  of: 10000
  rate: 0.021
  low: 0.018368184046646134
  high: 0.023999686392462048
mean_steps_to_track: 243.22380952380954
reached_any:
  count: 218
  of: 10000
  rate: 0.0218
  low: 0.019116156600753505
  high: 0.024851099440961588
mean_return: 438.7760299999988
mean_steps: 487.0295
