episodes: 20000
seed: 0
collisions:
  count: 9254
  of: 20000
  rate: 0.4627
  low: 0.4557976124899472
  high: 0.46961671339983824
coverage: 0.6900125234375004
tracking_success:
  count: 0
  of: 20000
  rate: 0.0
  low: 0.0
  high: 0.00019203605610462553
found:
  count: 16257
  of: 20000
  rate: 0.81285
  low: 0.8073846397571385
  high: 0.8181952032825568
mean_steps_to_find: 188.26099526357876
reached_safely:
  count: 813
  of: 20000
  rate: 0.04065
  low: 0.03800019746442594
  high: 0.04347622606031738
mean_steps_to_track: 524.6469864698647
reached_any:
  count: 1046
  of: 20000
  rate: 0.0523
  low: 0.049299616971929236
  high: 0.05547233211270684
mean_return: 0.0
mean_steps: 720.01995
