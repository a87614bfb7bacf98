# The bands of the long-literal profile's checked cells ([low, high] by paper item, row and metric;
# a cell without one is not checked), blessed by `repro bands --profile long-literal --bless`.
table5:
  ddpg3c: {convergence_reward: [-209.0, 203.8]}
  td3: {convergence_reward: [-14.4, 7.0]}
table6:
  td3: {collision_rate: [0.0, 0.0546], tracking_success: [0.0, 0.05], reached_safely: [0.0028, 0.1028]}
  ddpg3c: {collision_rate: [0.0, 1.0], tracking_success: [0.0, 0.005], reached_safely: [0.0, 0.7998]}
