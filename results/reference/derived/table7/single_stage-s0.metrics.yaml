episodes: 20000
collisions:
  count: 10811
  of: 20000
  rate: 0.54055
  low: 0.5336361786708981
  high: 0.5474482472049518
coverage: 0.6002321953125052
tracking_success:
  count: 1906
  of: 20000
  rate: 0.0953
  low: 0.0913079519700874
  high: 0.09944748201372366
found:
  count: 15411
  of: 20000
  rate: 0.77055
  low: 0.7646709362630297
  high: 0.7763251530270119
mean_steps_to_find: 258.4539614561028
reached:
  count: 13498
  of: 20000
  rate: 0.6749
  low: 0.6683752067467559
  high: 0.6813576190408188
mean_steps_to_track: 316.5960142243295
mean_return: 0.0
mean_steps: 695.3642
