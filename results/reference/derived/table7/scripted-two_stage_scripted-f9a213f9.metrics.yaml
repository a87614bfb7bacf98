episodes: 20000
seed: 0
collisions:
  count: 847
  of: 20000
  rate: 0.04235
  low: 0.039645748159970705
  high: 0.04523002244218186
coverage: 0.8379227421874824
tracking_success:
  count: 16988
  of: 20000
  rate: 0.8494
  low: 0.8443761208613167
  high: 0.8542896843426775
found:
  count: 17990
  of: 20000
  rate: 0.8995
  low: 0.8952560406406592
  high: 0.9035905225505131
mean_steps_to_find: 308.16147859922177
reached_safely:
  count: 17276
  of: 20000
  rate: 0.8638
  low: 0.8589764189166992
  high: 0.8684838556488791
mean_steps_to_track: 366.8415142394073
reached_any:
  count: 17496
  of: 20000
  rate: 0.8748
  low: 0.8701413134519931
  high: 0.8793147363203508
mean_return: 0.0
mean_steps: 972.6857
