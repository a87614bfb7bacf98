actors:
  search: 9783f04494a4508106305d78fa5ec81e233ab1bd7aa1f909182bc2c060c742b7
  tracking: c8cf266f21f5f151c5870c516f673569df41bf67b8723986b20b8d968b47793a
episodes: 10000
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
scenarios:
  scenarios/fig10a.yaml: 78dccea1a7f1cb2a0b7ad278d4aa8fcc9e1ccffc5665f9a5398d7d0a704478e7
  scenarios/fig10b.yaml: f170b29f567151015130f0172ad5d125b05c2bac8c5fb4ea3e1249cd789e544b
  scenarios/fig10c.yaml: 496f0de67f75f01138bbd213397294a452f9d9ad60dde39b51d99733b78634bd
