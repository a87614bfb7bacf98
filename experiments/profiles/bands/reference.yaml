# The bands of the reference profile's checked cells ([low, high] by paper item, row and metric;
# a cell without one is not checked), blessed by `repro bands --profile reference --bless`.
table3:
  ddpg3c: {convergence_reward: [310.5, 381.0], convergence_step: [125639.1, 241623.8]}
  td3: {convergence_reward: [238.2, 402.9], convergence_step: [146750.5, 252999.9]}
  ddpg: {convergence_reward: [98.2, 399.5], convergence_step: [158093.8, 266156.2]}
table4:
  ddpg: {collision_rate: [0.0, 0.2294], coverage: [0.3781, 0.9308]}
  td3: {collision_rate: [0.0, 0.0871], coverage: [0.6224, 0.901]}
  ddpg3c: {collision_rate: [0.0116, 0.0733], coverage: [0.7269, 0.8423]}
table5:
  ddpg3c: {convergence_reward: [3514.5, 3998.3], convergence_step: [0.0, 5909312.4]}
  td3: {convergence_reward: [3430.5, 3869.3], convergence_step: [257765.8, 432276.2]}
  ddpg: {convergence_reward: [3363.0, 3795.0], convergence_step: [259694.8, 435491.2]}
table6:
  ddpg: {collision_rate: [0.0508, 0.164], tracking_success: [0.6462, 0.8212], reached_safely: [0.8344, 0.9494]}
  td3: {collision_rate: [0.0178, 0.1285], tracking_success: [0.5691, 0.7738], reached_safely: [0.8649, 0.98]}
  ddpg3c: {collision_rate: [0.0414, 0.1236], tracking_success: [0.5694, 0.912], reached_safely: [0.876, 0.9572]}
table7:
  two_stage: {steps_to_find: [196.4, 236.1], steps_to_track: [262.1, 300.0], collision_rate: [0.064, 0.1911]}
  single_stage: {steps_to_find: [226.4, 293.7], steps_to_track: [284.8, 411.6], collision_rate: [0.0921, 0.2818]}
