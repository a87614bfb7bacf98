# The bands of the wide128 profile's checked cells ([low, high] by paper item, row and metric;
# a cell without one is not checked), blessed by `repro bands --profile wide128 --bless`.
table5:
  ddpg3c: {convergence_reward: [-4471.2, 10827.4]}
  td3: {convergence_reward: [2173.4, 3285.1]}
  ddpg: {convergence_reward: [2678.3, 4042.5]}
table6:
  ddpg: {collision_rate: [0.1309, 0.2309], tracking_success: [0.6389, 0.7389], reached_safely: [0.769, 0.869]}
  td3: {collision_rate: [0.1944, 0.2944], tracking_success: [0.3864, 0.4864], reached_safely: [0.6703, 0.7703]}
  ddpg3c: {collision_rate: [0.0, 1.0], tracking_success: [0.0, 1.0], reached_safely: [0.1849, 1.0]}
