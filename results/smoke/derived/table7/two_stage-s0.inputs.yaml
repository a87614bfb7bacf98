actors:
  search: 4caf0ba27a3b9437c115b0b6a2e38bf1c2095ef4f2de4fe8a8531171fa930c8c
  tracking: ae5358744bd2eba846daf499bec032c28f53283b9879b779b42acca14b45af10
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
