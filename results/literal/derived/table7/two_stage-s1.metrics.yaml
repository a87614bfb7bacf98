episodes: 20000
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
reached:
  count: 1046
  of: 20000
  rate: 0.0523
  low: 0.049299616971929236
  high: 0.05547233211270684
mean_steps_to_track: 475.2332695984704
mean_return: 0.0
mean_steps: 720.01995
