# The bands of the smoke profile's checked cells ([low, high] by paper item, row and metric;
# a cell without one is not checked), blessed by `repro bands --profile smoke --bless`.
table3:
  ddpg3c: {convergence_reward: [-140.2, -76.8], convergence_step: [500.0, 3500.0]}
  td3: {convergence_reward: [-148.7, -82.5], convergence_step: [500.0, 3500.0]}
  ddpg: {convergence_reward: [-145.4, -80.2], convergence_step: [368.0, 3280.0]}
table4:
  ddpg: {collision_rate: [0.7943, 1.0], coverage: [0.2704, 0.3704]}
  td3: {collision_rate: [0.843, 1.0], coverage: [0.2533, 0.3533]}
  ddpg3c: {collision_rate: [0.7943, 1.0], coverage: [0.2267, 0.3267]}
table5:
  ddpg3c: {convergence_reward: [-248.1, -148.8], convergence_step: [366.5, 3277.5]}
  td3: {convergence_reward: [-248.3, -148.9], convergence_step: [500.0, 3500.0]}
  ddpg: {convergence_reward: [-248.3, -148.9], convergence_step: [500.0, 3500.0]}
table6:
  ddpg: {collision_rate: [0.843, 1.0], tracking_success: [0.0, 0.157], reached_safely: [0.0, 0.157]}
  td3: {collision_rate: [0.843, 1.0], tracking_success: [0.0, 0.157], reached_safely: [0.0, 0.157]}
  ddpg3c: {collision_rate: [0.843, 1.0], tracking_success: [0.0, 0.157], reached_safely: [0.0, 0.157]}
table7:
  two_stage: {steps_to_find: [56.6, 109.9], collision_rate: [0.843, 1.0]}
  single_stage: {steps_to_find: [30.0, 70.0], collision_rate: [0.843, 1.0]}
