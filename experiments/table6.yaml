# Table 6 (paper §5.2): tracking-stage evaluation over 10,000 episodes.
reproduces: {paper: Table 6, section: '5.2', what: 'Tracking stage: collisions and tracking successes of 10,000 episodes'}
needs: [{task: tracking, algorithms: [ddpg, td3, ddpg3c]}]
training: {steps: 7000000, batch: 1024, hidden: [400, 300], warmup: 10000}
evaluation: {episodes: 10000, seed: 0}
seeds: [0, 1, 2]
profiles:
  paper: {}
  reference:
    # The learning study chose this world and gamma on training seeds 0 and 1 (docs/LEARNING.md).
    chosen_on_seeds: [0, 1]
    # Ten training seeds (issue 33): the run is the unit of every verdict.
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
    training: {steps: 400000, batch: 256, hidden: [64, 64], gamma: 0.95}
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
    training: {steps: 200000, batch: 256, hidden: [64, 64]}
    why: >-
      The paper's reading of Eq. 17 and 20 as printed: d in r_pro in metres, d_target
      normalized by the sensor's 200 m (SPEC's world), so that the report can say with numbers
      what the reference's two departures change. Same networks, batch and seeds as the
      reference; 200k steps, half the reference's tracking budget: in metres TD3 (64-64,
      seed 0) held the target in 0.0 % of episodes at each of 200k, 400k, 600k, 800k and 1M
      steps (issue 12's measurements, docs/LEARNING.md), so more steps would not change the
      table.
  wide128:
    training: {steps: 400000, batch: 256, hidden: [128, 128], gamma: 0.95}
    world: {proximity_unit: 200, target_offset_range: 25, obstacle_offset_range: 50}
    seeds: {ddpg: [0], td3: [0], ddpg3c: [0, 1]}
    why: >-
      The reference with 128-128 networks (issue 22's width ladder, docs/LEARNING.md): the same
      world, γ, budget and batch, so that a difference from the reference is the networks'
      width alone; DDPG-3C on seeds 0 and 1, TD3 and DDPG on seed 0.
  wide400:
    training: {steps: 400000, batch: 256, hidden: [400, 300], gamma: 0.95}
    world: {proximity_unit: 200, target_offset_range: 25, obstacle_offset_range: 50}
    seeds: {ddpg: [0], td3: [0], ddpg3c: [0, 1]}
    why: >-
      The reference with Table 2's 400-300 networks (issue 22's width ladder,
      docs/LEARNING.md): the paper's shape at the reference's world, γ, budget and batch
      (batch 256, not the paper's 1024; a DDPG-3C run costs 1.7 h on both cores of a
      quiet machine here, 3.2 h on one core beside another run); DDPG-3C
      on seeds 0 and 1, TD3 and DDPG on seed 0.
  long-reference:
    training: {steps: 3200000, batch: 256, hidden: [64, 64], gamma: 0.95}
    world: {proximity_unit: 200, target_offset_range: 25, obstacle_offset_range: 50}
    seeds: {ddpg: [], td3: [], ddpg3c: [0, 1]}
    why: >-
      The reference at the paper's step budget (issue 34, docs/LEARNING.md): 3.2 M env steps,
      about Table 5's convergence step of DDPG-3C (~3 M), with the reference's world, gamma,
      64-64 networks and batch 256, so that a difference from the reference is the budget
      alone; DDPG-3C on seeds 0 and 1.
  long-literal:
    training: {steps: 3200000, batch: 256, hidden: [64, 64]}
    seeds: {ddpg: [], td3: [0], ddpg3c: [0, 1]}
    why: >-
      The literal reading (d in r_pro in metres, SPEC's world and gamma) at the paper's step
      budget (issue 34, docs/LEARNING.md): 3.2 M env steps, 16 times the literal profile's,
      to ask whether the paper's reward as printed learns to track given the paper's budget;
      DDPG-3C on seeds 0 and 1, TD3 on seed 0.
  long-b1024:
    training: {steps: 3200000, batch: 1024, hidden: [64, 64], gamma: 0.95}
    world: {proximity_unit: 200, target_offset_range: 25, obstacle_offset_range: 50}
    seeds: {ddpg: [], td3: [], ddpg3c: [0]}
    why: >-
      long-reference at the paper's batch 1024 (Table 2; about 4 times the work of an update
      at batch 256), DDPG-3C on seed 0 (issue 34).
  smoke:
    training: {steps: 2000, batch: 32, hidden: [16, 16], warmup: 500}
    evaluation: {episodes: 50}
    seeds: [0]
    why: Seconds, for CI and a first run; it checks that everything runs, not what it learns.
checks:
  # Paper-profile bands: ±2 percentage points.
  - {row: ddpg, metric: collision_rate, paper: 0.0316, bands: {paper: [0.0116, 0.0516], smoke: [0.843, 1.0], literal: [0.0, 1.0], reference: [0.0508, 0.164], wide128: [0.1309, 0.2309], wide400: [0.3218, 0.4218]}}
  - {row: td3, metric: collision_rate, paper: 0.0274, bands: {paper: [0.0074, 0.0474], smoke: [0.843, 1.0], literal: [0.0, 1.0], reference: [0.0178, 0.1285], wide128: [0.1944, 0.2944], wide400: [0.2242, 0.3242]}}
  - {row: ddpg3c, metric: collision_rate, paper: 0.0189, bands: {paper: [0.0, 0.0389], smoke: [0.843, 1.0], literal: [0.0, 0.641], reference: [0.0414, 0.1236], wide128: [0.0, 1.0], wide400: [0.0, 1.0]}}
  - {row: ddpg, metric: tracking_success, paper: 0.9357, bands: {paper: [0.9157, 0.9557], smoke: [0.0, 0.157], literal: [0.0, 0.005], reference: [0.6462, 0.8212], wide128: [0.6389, 0.7389], wide400: [0.2795, 0.3795]}}
  - {row: td3, metric: tracking_success, paper: 0.9397, bands: {paper: [0.9197, 0.9597], smoke: [0.0, 0.157], literal: [0.0, 0.005], reference: [0.5691, 0.7738], wide128: [0.3864, 0.4864], wide400: [0.0131, 0.1131]}}
  - {row: ddpg3c, metric: tracking_success, paper: 0.9512, bands: {paper: [0.9312, 0.9712], smoke: [0.0, 0.157], literal: [0.0, 0.005], reference: [0.5694, 0.912], wide128: [0.0, 1.0], wide400: [0.0, 0.7051]}}
  # Table 6 read with Table 7's criterion (within 20 m for 10 consecutive steps at some point):
  # the paper never defines Table 6's success (SPEC §5); the strict reading above is the goal.
  - {row: ddpg, metric: reached_safely, paper: 0.9357, bands: {paper: [0.9157, 0.9557], smoke: [0.0, 0.157], literal: [0.0, 0.0919], reference: [0.8344, 0.9494], wide128: [0.769, 0.869], wide400: [0.5631, 0.6631]}}
  - {row: td3, metric: reached_safely, paper: 0.9397, bands: {paper: [0.9197, 0.9597], smoke: [0.0, 0.157], literal: [0.0, 0.1052], reference: [0.8649, 0.98], wide128: [0.6703, 0.7703], wide400: [0.4515, 0.5515]}}
  - {row: ddpg3c, metric: reached_safely, paper: 0.9512, bands: {paper: [0.9312, 0.9712], smoke: [0.0, 0.157], literal: [0.0, 0.0841], reference: [0.876, 0.9572], wide128: [0.1849, 1.0], wide400: [0.0, 1.0]}}
claims:
  - {says: 'Collisions: DDPG > TD3 > DDPG-3C (§5.2, Table 6)', metric: collision_rate, descending: [ddpg, td3, ddpg3c]}
  - {says: 'Tracking success: DDPG-3C > TD3 > DDPG (§5.2, Table 6)', metric: tracking_success, descending: [ddpg3c, td3, ddpg]}
# A yardstick of what a hand-written controller reaches on the same episodes (not the paper's).
scripted: [{policy: pursuit, task: tracking, episodes: 10000}]
