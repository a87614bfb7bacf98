episodes: 20000
seed: 0
collisions:
  count: 1678
  of: 20000
  rate: 0.0839
  low: 0.08013719518311097
  high: 0.08782261722277931
coverage: 0.642283929687501
tracking_success:
  count: 0
  of: 20000
  rate: 0.0
  low: 0.0
  high: 0.00019203605610462553
found:
  count: 17704
  of: 20000
  rate: 0.8852
  low: 0.8807078425322402
  high: 0.8895442128901366
mean_steps_to_find: 255.01248305467692
reached_safely:
  count: 1196
  of: 20000
  rate: 0.0598
  low: 0.05659756399820913
  high: 0.06317150454558539
mean_steps_to_track: 530.3244147157191
reached_any:
  count: 1272
  of: 20000
  rate: 0.0636
  low: 0.06030094506354619
  high: 0.06706666400622194
mean_return: 0.0
mean_steps: 949.1042
