episodes: 20000
collisions:
  count: 1791
  of: 20000
  rate: 0.08955
  low: 0.08567116209510957
  high: 0.09358648030334672
coverage: 0.7182356171874978
tracking_success:
  count: 1352
  of: 20000
  rate: 0.0676
  low: 0.06420295395670755
  high: 0.07116311882461171
found:
  count: 17704
  of: 20000
  rate: 0.8852
  low: 0.8807078425322402
  high: 0.8895442128901366
mean_steps_to_find: 255.01248305467692
reached:
  count: 16367
  of: 20000
  rate: 0.81835
  low: 0.8129455960426204
  high: 0.8236321346004578
mean_steps_to_track: 386.80937251787134
mean_return: 0.0
mean_steps: 951.17255
