episodes: 20000
collisions:
  count: 5305
  of: 20000
  rate: 0.26525
  low: 0.2591772044184855
  high: 0.2714129565098556
coverage: 0.688823593750004
tracking_success:
  count: 1719
  of: 20000
  rate: 0.08595
  low: 0.08214451914119689
  high: 0.08991450591686334
found:
  count: 18407
  of: 20000
  rate: 0.92035
  low: 0.9165164270335234
  high: 0.9240221282541093
mean_steps_to_find: 250.33101537458575
reached:
  count: 17072
  of: 20000
  rate: 0.8536
  low: 0.8486328319781707
  high: 0.8584313601229522
mean_steps_to_track: 356.6858598875352
mean_return: 0.0
mean_steps: 879.38645
