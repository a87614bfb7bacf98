episodes: 20000
seed: 0
collisions:
  count: 2161
  of: 20000
  rate: 0.10805
  low: 0.10382257423836193
  high: 0.11242796282601848
coverage: 0.8175689999999955
tracking_success:
  count: 11102
  of: 20000
  rate: 0.5551
  low: 0.5482027576047858
  high: 0.5619760800218315
found:
  count: 19226
  of: 20000
  rate: 0.9613
  low: 0.9585370853635881
  high: 0.9638857421710499
mean_steps_to_find: 216.44564652033705
reached_safely:
  count: 17303
  of: 20000
  rate: 0.86515
  low: 0.8603460745662069
  high: 0.8698136815020198
mean_steps_to_track: 292.50164711321736
reached_any:
  count: 18862
  of: 20000
  rate: 0.9431
  low: 0.9398036233729674
  high: 0.9462261942741128
mean_return: 0.0
mean_steps: 947.69845
