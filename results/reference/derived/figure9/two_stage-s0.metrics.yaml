episodes: 10000
collisions:
  count: 1701
  of: 10000
  rate: 0.1701
  low: 0.162863016333118
  high: 0.1775903457918544
coverage: 0.7977099531249996
tracking_success:
  count: 1886
  of: 10000
  rate: 0.1886
  low: 0.18105292301763248
  high: 0.19638623116762488
found:
  count: 9094
  of: 10000
  rate: 0.9094
  low: 0.9036158051806247
  high: 0.9148697769534653
mean_steps_to_find: 200.92698482515945
reached:
  count: 8700
  of: 10000
  rate: 0.87
  low: 0.8632662286896442
  high: 0.876449612516055
mean_steps_to_track: 320.1312643678161
mean_return: 0.0
mean_steps: 892.8567
