episodes: 20000
seed: 0
collisions:
  count: 3899
  of: 20000
  rate: 0.19495
  low: 0.18951836803346778
  high: 0.20049879316436164
coverage: 0.6996274609374984
tracking_success:
  count: 6525
  of: 20000
  rate: 0.32625
  low: 0.3197862331405323
  high: 0.3327804993889641
found:
  count: 18037
  of: 20000
  rate: 0.90185
  low: 0.8976491996770679
  high: 0.9058964609446409
mean_steps_to_find: 249.30886511060598
reached_safely:
  count: 14690
  of: 20000
  rate: 0.7345
  low: 0.7283352509489572
  high: 0.7405746841407298
mean_steps_to_track: 326.15493533015655
reached_any:
  count: 17208
  of: 20000
  rate: 0.8604
  low: 0.8555276043833717
  high: 0.8651339760273882
mean_return: 0.0
mean_steps: 898.82995
