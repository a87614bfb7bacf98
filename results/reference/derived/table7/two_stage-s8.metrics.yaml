episodes: 20000
seed: 0
collisions:
  count: 2614
  of: 20000
  rate: 0.1307
  low: 0.1260993358843183
  high: 0.13544250194672056
coverage: 0.8241291171874973
tracking_success:
  count: 14594
  of: 20000
  rate: 0.7297
  low: 0.7235013189752331
  high: 0.7358104596605926
found:
  count: 19134
  of: 20000
  rate: 0.9567
  low: 0.9537904526050448
  high: 0.9594341416613091
mean_steps_to_find: 231.89103167137034
reached_safely:
  count: 16788
  of: 20000
  rate: 0.8394
  low: 0.8342463874893914
  high: 0.8444232584357249
mean_steps_to_track: 294.4305456278294
reached_any:
  count: 18714
  of: 20000
  rate: 0.9357
  low: 0.9322161904900994
  high: 0.9390164692906109
mean_return: 0.0
mean_steps: 939.54935
