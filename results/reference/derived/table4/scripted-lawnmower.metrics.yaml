episodes: 10000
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
reached:
  count: 218
  of: 10000
  rate: 0.0218
  low: 0.019116156600753505
  high: 0.024851099440961588
mean_steps_to_track: 239.954128440367
mean_return: 438.7760299999988
mean_steps: 487.0295
