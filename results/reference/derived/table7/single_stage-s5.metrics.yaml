episodes: 20000
seed: 0
collisions:
  count: 3129
  of: 20000
  rate: 0.15645
  low: 0.15148129392438967
  high: 0.1615506540497598
coverage: 0.7360849374999979
tracking_success:
  count: 7158
  of: 20000
  rate: 0.3579
  low: 0.35128408970399827
  high: 0.36457048694314664
found:
  count: 18384
  of: 20000
  rate: 0.9192
  low: 0.9153420311393203
  high: 0.9228969658312416
mean_steps_to_find: 257.58768494342905
reached_safely:
  count: 15308
  of: 20000
  rate: 0.7654
  low: 0.7594766289114023
  high: 0.7712214383500173
mean_steps_to_track: 329.2577737130912
reached_any:
  count: 17775
  of: 20000
  rate: 0.88875
  low: 0.8843172686303612
  high: 0.8930334233360174
mean_return: 0.0
mean_steps: 931.2797
