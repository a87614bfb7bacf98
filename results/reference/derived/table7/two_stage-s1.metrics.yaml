episodes: 20000
collisions:
  count: 7484
  of: 20000
  rate: 0.3742
  low: 0.3675181530545332
  high: 0.3809301632171827
coverage: 0.7339947734374986
tracking_success:
  count: 1950
  of: 20000
  rate: 0.0975
  low: 0.09346585350564407
  high: 0.10168873551952015
found:
  count: 16257
  of: 20000
  rate: 0.81285
  low: 0.8073846397571385
  high: 0.8181952032825568
mean_steps_to_find: 188.26099526357876
reached:
  count: 15095
  of: 20000
  rate: 0.75475
  low: 0.748738802793319
  high: 0.7606633548360958
mean_steps_to_track: 275.98304074196756
mean_return: 0.0
mean_steps: 775.01655
