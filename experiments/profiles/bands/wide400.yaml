# The bands of the wide400 profile's checked cells ([low, high] by paper item, row and metric;
# a cell without one is not checked), blessed by `repro bands --profile wide400 --bless`.
table5:
  ddpg3c: {convergence_reward: [-10780.1, 15259.4]}
  td3: {convergence_reward: [1392.0, 2113.0]}
  ddpg: {convergence_reward: [1877.7, 2841.6]}
table6:
  ddpg: {collision_rate: [0.3218, 0.4218], tracking_success: [0.2795, 0.3795], reached_safely: [0.5631, 0.6631]}
  td3: {collision_rate: [0.2242, 0.3242], tracking_success: [0.0131, 0.1131], reached_safely: [0.4515, 0.5515]}
  ddpg3c: {collision_rate: [0.0, 1.0], tracking_success: [0.0, 0.7051], reached_safely: [0.0, 1.0]}
