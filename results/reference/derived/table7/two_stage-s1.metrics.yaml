episodes: 20000
seed: 0
collisions:
  count: 3850
  of: 20000
  rate: 0.1925
  low: 0.18709514298708987
  high: 0.19802295918741444
coverage: 0.8141065703124979
tracking_success:
  count: 14809
  of: 20000
  rate: 0.74045
  low: 0.7343286006006103
  high: 0.746479049260009
found:
  count: 18821
  of: 20000
  rate: 0.94105
  low: 0.937700282712577
  high: 0.9442303222823333
mean_steps_to_find: 212.39641889378885
reached_safely:
  count: 15767
  of: 20000
  rate: 0.78835
  low: 0.7826337869221464
  high: 0.7939554658842981
mean_steps_to_track: 281.1329358787341
reached_any:
  count: 18488
  of: 20000
  rate: 0.9244
  low: 0.9206542110289154
  high: 0.9279827887666628
mean_return: 0.0
mean_steps: 905.85295
