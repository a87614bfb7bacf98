# Table 6 (paper §5.2): tracking-stage evaluation over 10,000 episodes.
reproduces: {paper: Table 6, section: '5.2', what: 'Tracking stage: collisions and tracking successes of 10,000 episodes'}
needs: [{task: tracking, algorithms: [ddpg, td3, ddpg3c]}]
training: {steps: 7000000, batch: 1024, hidden: [400, 300], warmup: 10000}
evaluation: {episodes: 10000, seed: 0}
seeds: [0, 1, 2]
profiles:
  paper: {}
  reference:
    training: {steps: 400000, batch: 256, hidden: [64, 64]}
    world: {proximity_unit: 200, target_offset_range: 50}
    why: >-
      The paper's budget (millions of steps, batch 1024, 400-300 networks) takes weeks on two
      cores (45 ms per DDPG-3C update); 64-64 networks learn search as well per step as 128-128
      at a third of the cost, and 200k steps of search, 400k of tracking are what a sitting
      here affords. Two departures from SPEC's world, for tracking and single-stage only
      (search reads neither): d in r_pro (Eq. 17, 20) in sensor ranges of 200 m, and d_target
      normalized by 50 m instead of the sensor's 200 m; in metres and at 200 m tracking never
      learns (docs/LEARNING.md, "The learning study").
  literal:
    training: {steps: 200000, batch: 256, hidden: [64, 64]}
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
  # Paper-profile bands: ±2 percentage points.
  - {row: ddpg, metric: collision_rate, paper: 0.0316, bands: {paper: [0.0116, 0.0516], smoke: [0.843, 1.0], reference: [0.0157, 0.1273], literal: [0.2221, 0.3424]}}
  - {row: td3, metric: collision_rate, paper: 0.0274, bands: {paper: [0.0074, 0.0474], smoke: [0.843, 1.0], reference: [0.0914, 0.2075], literal: [0.0574, 0.1719]}}
  - {row: ddpg3c, metric: collision_rate, paper: 0.0189, bands: {paper: [0.0, 0.0389], smoke: [0.843, 1.0], reference: [0.036, 0.1452], literal: [0.0632, 0.1736]}}
  - {row: ddpg, metric: tracking_success, paper: 0.9357, bands: {paper: [0.9157, 0.9557], smoke: [0.0, 0.157], reference: [0.1402, 0.2582], literal: [0.0, 0.0502]}}
  - {row: td3, metric: tracking_success, paper: 0.9397, bands: {paper: [0.9197, 0.9597], smoke: [0.0, 0.157], reference: [0.1831, 0.3025], literal: [0.0, 0.0502]}}
  - {row: ddpg3c, metric: tracking_success, paper: 0.9512, bands: {paper: [0.9312, 0.9712], smoke: [0.0, 0.157], reference: [0.1015, 0.2131], literal: [0.0, 0.0501]}}
  # Table 6 read with Table 7's criterion (within 20 m for 10 consecutive steps at some point):
  # the paper never defines Table 6's success (SPEC §5); the strict reading above is the goal.
  - {row: ddpg, metric: reached, paper: 0.9357, bands: {paper: [0.9157, 0.9557], smoke: [0.0, 0.157], reference: [0.8851, 0.9958], literal: [0.0, 0.0794]}}
  - {row: td3, metric: reached, paper: 0.9397, bands: {paper: [0.9197, 0.9597], smoke: [0.0, 0.157], reference: [0.8658, 0.978], literal: [0.0, 0.0994]}}
  - {row: ddpg3c, metric: reached, paper: 0.9512, bands: {paper: [0.9312, 0.9712], smoke: [0.0, 0.157], reference: [0.8441, 0.9538], literal: [0.0, 0.0883]}}
claims:
  - {says: 'Collisions: DDPG > TD3 > DDPG-3C (§5.2, Table 6)', metric: collision_rate, descending: [ddpg, td3, ddpg3c]}
  - {says: 'Tracking success: DDPG-3C > TD3 > DDPG (§5.2, Table 6)', metric: tracking_success, descending: [ddpg3c, td3, ddpg]}
# A yardstick of what a hand-written controller reaches on the same episodes (not the paper's).
scripted: [{policy: pursuit, task: tracking, episodes: 10000}]
