episodes: 10000
seed: 0
collisions:
  count: 135
  of: 10000
  rate: 0.0135
  low: 0.011417697708664352
  high: 0.015955932706003973
coverage: 0.5759385937500013
tracking_success:
  count: 9491
  of: 10000
  rate: 0.9491
  low: 0.9446170486207442
  high: 0.9532380440427141
found:
  count: 9861
  of: 10000
  rate: 0.9861
  low: 0.9836115504819097
  high: 0.9882151263021183
mean_steps_to_find: 101.16671737146333
reached_safely:
  count: 9591
  of: 10000
  rate: 0.9591
  low: 0.9550385735963716
  high: 0.962808839099673
mean_steps_to_track: 174.9596496715671
reached_any:
  count: 9652
  of: 10000
  rate: 0.9652
  low: 0.9614255307098479
  high: 0.9686171972060743
mean_return: 3485.9739610589013
mean_steps: 496.3879
