task: single_stage
algorithm: ddpg3c
agent:
  critics: 3
  reduce: !mean_lowest 2
  policy_delay: 1
  target_noise: null
  actor_critic: 0
  gamma: 0.99
  tau: 0.005
  lr_actor: 0.001
  lr_critic: 0.001
  hidden:
  - 64
  - 64
env:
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
  target_offset_range: 25.0
  obstacle_offset_range: 50.0
  cell: 10.0
  step_cost: 0.1
  coverage_ratio: 0.001
  complete_fraction: 0.95
  complete_reward: 300.0
  collision_reward: -200.0
  proximity_gain: 5.0
  proximity_unit: 200.0
  find_reward: 100.0
max_steps: 1000
steps: 400000
batch: 256
warmup: 10000
exploration_sigma: 0.1
replay_capacity: 1000000
seed: 6
