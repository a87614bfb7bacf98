# The bands of the literal profile's checked cells ([low, high] by paper item, row and metric;
# a cell without one is not checked), blessed by `repro bands --profile literal --bless`.
table5:
  ddpg3c: {convergence_reward: [-295.3, 220.1], convergence_step: [147848.2, 251338.8]}
  td3: {convergence_reward: [-233.9, 207.2], convergence_step: [122280.7, 258843.3]}
  ddpg: {convergence_reward: [-185.0, -24.4], convergence_step: [148425.9, 251150.1]}
table6:
  ddpg: {collision_rate: [0.0, 1.0], tracking_success: [0.0, 0.005], reached_safely: [0.0, 0.0919]}
  td3: {collision_rate: [0.0, 1.0], tracking_success: [0.0, 0.005], reached_safely: [0.0, 0.1052]}
  ddpg3c: {collision_rate: [0.0, 0.641], tracking_success: [0.0, 0.005], reached_safely: [0.0, 0.0841]}
table7:
  two_stage: {steps_to_find: [0.0, 766.3], steps_to_track: [438.5, 610.9], collision_rate: [0.0, 1.0]}
  single_stage: {steps_to_find: [60.0, 515.2], steps_to_track: [192.9, 903.4], collision_rate: [0.0, 1.0]}
