# The bands of the long-reference profile's checked cells ([low, high] by paper item, row and metric;
# a cell without one is not checked), blessed by `repro bands --profile long-reference --bless`.
table5:
  ddpg3c: {convergence_reward: [2796.1, 4915.5]}
table6:
  ddpg3c: {collision_rate: [0.0, 0.6417], tracking_success: [0.1101, 1.0], reached_safely: [0.3826, 1.0]}
