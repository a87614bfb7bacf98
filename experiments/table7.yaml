# Table 7 (paper §5.3): two-stage against single-stage DDPG-3C over 20,000 whole-period episodes.
reproduces: {paper: Table 7, section: '5.3', what: 'Whole period: steps to find, steps to track and collision rate, two-stage vs single-stage'}
needs:
  - {task: search, algorithms: [ddpg3c]}
  - {task: tracking, algorithms: [ddpg3c]}
  - {task: single_stage, algorithms: [ddpg3c]}
whole_period: {algorithm: ddpg3c, methods: [two_stage, single_stage]}
training: {steps: 7000000, batch: 1024, hidden: [400, 300], warmup: 10000}
evaluation: {episodes: 20000, seed: 0}
seeds: [0, 1, 2]
profiles:
  paper: {}
  reference:
    # The learning study chose this world and gamma on training seeds 0 and 1 (docs/LEARNING.md).
    chosen_on_seeds: [0, 1]
    # Ten training seeds (issue 33): the run is the unit of every verdict.
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
    training:
      steps: {search: 240000, tracking: 400000, single_stage: 400000}
      gamma: {search: 0.99, tracking: 0.95, single_stage: 0.99}
      batch: 256
      hidden: [64, 64]
    world: {proximity_unit: 200, target_offset_range: 25, obstacle_offset_range: 50}
    why: >-
      The paper's budget (millions of steps, batch 1024, 400-300 networks) takes weeks on two
      cores (45 ms per DDPG-3C update); 64-64 networks learn search as well per step as 128-128
      at a third of the cost, and 240k steps of search, 400k of tracking and single-stage are
      what a sitting here affords. Departures from SPEC, each chosen by rows of the learning
      study (docs/LEARNING.md; docs/CHOICES.md says why each): d_obs normalized by 50 m, not the
      sensor's 200 m (the 10 m safety margin is then 0.1 of the input's range, not 0.025); for
      tracking and single-stage, which read them, d in r_pro (Eq. 17, 20) in sensor ranges of
      200 m and d_target normalized by 25 m; γ 0.95 for tracking, SPEC's 0.99 for search and
      single-stage. In metres and at 200 m tracking never learns (the literal profile). Δt
      stays SPEC's 0.1 s: at 0.125 s search covers more, but tracking DDPG-3C collided in
      13-23 % of episodes against 6-9 % at 0.1 s.
  literal:
    training: {steps: {search: 200000, tracking: 200000, single_stage: 200000}, batch: 256, hidden: [64, 64]}
    why: >-
      The paper's reading of Eq. 17 and 20 as printed: d in r_pro in metres, d_target
      normalized by the sensor's 200 m (SPEC's world), so that the report can say with numbers
      what the reference's two departures change. Same networks, batch and seeds as the
      reference; 200k steps, half the reference's tracking budget: in metres TD3 (64-64,
      seed 0) held the target in 0.0 % of episodes at each of 200k, 400k, 600k, 800k and 1M
      steps (issue 12's measurements, docs/LEARNING.md), so more steps would not change the
      table.
  smoke:
    training: {steps: 2000, batch: 32, hidden: [16, 16], warmup: 500}
    evaluation: {episodes: 50}
    seeds: [0]
    why: Seconds, for CI and a first run; it checks that everything runs, not what it learns.
checks:
  # Paper-profile bands: ±20 % of the steps, ±2 percentage points of the rate.
  - {row: two_stage, metric: steps_to_find, paper: 171.27, bands: {paper: [137.0, 205.5], smoke: [56.6, 109.9], literal: [0.0, 766.3], reference: [196.4, 236.1]}}
  - {row: two_stage, metric: steps_to_track, paper: 354.54, bands: {paper: [283.6, 425.4], literal: [438.5, 610.9], reference: [262.1, 300.0]}}
  - {row: two_stage, metric: collision_rate, paper: 0.0407, bands: {paper: [0.0207, 0.0607], smoke: [0.843, 1.0], literal: [0.0, 1.0], reference: [0.064, 0.1911]}}
  - {row: single_stage, metric: steps_to_find, paper: 313.78, bands: {paper: [251.0, 376.5], smoke: [30.0, 70.0], literal: [60.0, 515.2], reference: [226.4, 293.7]}}
  - {row: single_stage, metric: steps_to_track, paper: 481.68, bands: {paper: [385.3, 578.0], literal: [192.9, 903.4], reference: [284.8, 411.6]}}
  - {row: single_stage, metric: collision_rate, paper: 0.0451, bands: {paper: [0.0251, 0.0651], smoke: [0.843, 1.0], literal: [0.0, 1.0], reference: [0.0921, 0.2818]}}
claims:
  - {says: 'Two-stage finds the target sooner than single-stage (§5.3, Table 7)', metric: steps_to_find, descending: [single_stage, two_stage]}
  - {says: 'Two-stage tracks the target sooner than single-stage (§5.3, Table 7)', metric: steps_to_track, descending: [single_stage, two_stage]}
  - {says: 'Two-stage collides less than single-stage (§5.3, Table 7)', metric: collision_rate, descending: [single_stage, two_stage]}
# A yardstick of what a hand-written controller reaches on the same episodes (not the paper's).
scripted: [{policy: two_stage_scripted, task: whole_period, episodes: 20000}]
