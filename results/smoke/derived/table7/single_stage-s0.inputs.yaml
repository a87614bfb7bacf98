actors:
  single_stage: 4e218db662203d36fea83ec24a9092b3f28bbd7e460203c5727f0981d58495d8
episodes: 50
eval_seed: 0
world:
  arena: 800.0
  obstacle_radius: 50.0
  obstacles: 2
  mass: 10.0
  dt: 0.1
  thrust_max: 400.0
  v_max: 40.0
  sensor_range: 200.0
  safety_distance: 10.0
  target_speed: 30.0
  spawn_clearance: 50.0
  spawn_speed_max: 5.0
  target_spawn_within: null
  cell: 10.0
  step_cost: 0.1
  coverage_ratio: 0.001
  complete_fraction: 0.95
  complete_reward: 300.0
  collision_reward: -200.0
  proximity_gain: 5.0
  find_reward: 100.0
scenarios: {}
