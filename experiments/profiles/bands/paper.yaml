# The bands of the paper profile's checked cells ([low, high] by paper item, row and metric;
# a cell without one is not checked): the paper's value with the tolerance each item states.
# Paper-profile bands: ±15 % of the reward, ±50 % of the step.
table3:
  ddpg3c: {convergence_reward: [510, 690], convergence_step: [1400000, 4200000]}
  td3: {convergence_reward: [476, 644], convergence_step: [2000000, 6000000]}
  ddpg: {convergence_reward: [476, 644], convergence_step: [3500000, 7000000]}
# Paper-profile bands: ±2 percentage points.
table4:
  ddpg: {collision_rate: [0.0343, 0.0743], coverage: [0.8592, 0.8992]}
  td3: {collision_rate: [0.0261, 0.0661], coverage: [0.8714, 0.9114]}
  ddpg3c: {collision_rate: [0.0149, 0.0549], coverage: [0.8817, 0.9217]}
table5:
  ddpg3c: {convergence_reward: [170, 230], convergence_step: [1500000, 4500000]}
  td3: {convergence_reward: [153, 207], convergence_step: [2000000, 6000000]}
  ddpg: {convergence_reward: [136, 184], convergence_step: [3500000, 7000000]}
# Paper-profile bands: ±2 percentage points.
table6:
  ddpg: {collision_rate: [0.0116, 0.0516], tracking_success: [0.9157, 0.9557], reached_safely: [0.9157, 0.9557]}
  td3: {collision_rate: [0.0074, 0.0474], tracking_success: [0.9197, 0.9597], reached_safely: [0.9197, 0.9597]}
  ddpg3c: {collision_rate: [0.0, 0.0389], tracking_success: [0.9312, 0.9712], reached_safely: [0.9312, 0.9712]}
# Paper-profile bands: ±20 % of the steps, ±2 percentage points of the rate.
table7:
  two_stage: {steps_to_find: [137.0, 205.5], steps_to_track: [283.6, 425.4], collision_rate: [0.0207, 0.0607]}
  single_stage: {steps_to_find: [251.0, 376.5], steps_to_track: [385.3, 578.0], collision_rate: [0.0251, 0.0651]}
