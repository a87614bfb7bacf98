episodes: 20000
seed: 0
collisions:
  count: 2331
  of: 20000
  rate: 0.11655
  low: 0.11217631955494187
  high: 0.12107095289648476
coverage: 0.8133027734374971
tracking_success:
  count: 14507
  of: 20000
  rate: 0.72535
  low: 0.7191213554669907
  high: 0.731492093882523
found:
  count: 19311
  of: 20000
  rate: 0.96555
  low: 0.9629316203409645
  high: 0.9679895748871966
mean_steps_to_find: 226.49241365025117
reached_safely:
  count: 17028
  of: 20000
  rate: 0.8514
  low: 0.8464029567667566
  high: 0.8562620802930132
mean_steps_to_track: 287.23778482499415
reached_any:
  count: 18997
  of: 20000
  rate: 0.94985
  low: 0.9467378736624688
  high: 0.9527893514978538
mean_return: 0.0
mean_steps: 949.61465
