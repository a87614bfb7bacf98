# Table 4 (paper §5.1): search-stage evaluation over 10,000 episodes.
reproduces: {paper: Table 4, section: '5.1', what: 'Search stage: collisions of 10,000 episodes and mean coverage'}
needs: [{task: search, algorithms: [ddpg, td3, ddpg3c]}]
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
    training: {steps: 240000, batch: 256, hidden: [64, 64]}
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
  smoke:
    training: {steps: 2000, batch: 32, hidden: [16, 16], warmup: 500}
    evaluation: {episodes: 50}
    seeds: [0]
    why: Seconds, for CI and a first run; it checks that everything runs, not what it learns.
checks:
  # Paper-profile bands: ±2 percentage points.
  - {row: ddpg, metric: collision_rate, paper: 0.0543, bands: {paper: [0.0343, 0.0743], smoke: [0.7943, 1.0], reference: [0.0, 0.2294]}}
  - {row: td3, metric: collision_rate, paper: 0.0461, bands: {paper: [0.0261, 0.0661], smoke: [0.843, 1.0], reference: [0.0, 0.0871]}}
  - {row: ddpg3c, metric: collision_rate, paper: 0.0349, bands: {paper: [0.0149, 0.0549], smoke: [0.7943, 1.0], reference: [0.0116, 0.0733]}}
  - {row: ddpg, metric: coverage, paper: 0.8792, bands: {paper: [0.8592, 0.8992], smoke: [0.2704, 0.3704], reference: [0.3781, 0.9308]}}
  - {row: td3, metric: coverage, paper: 0.8914, bands: {paper: [0.8714, 0.9114], smoke: [0.2533, 0.3533], reference: [0.6224, 0.901]}}
  - {row: ddpg3c, metric: coverage, paper: 0.9017, bands: {paper: [0.8817, 0.9217], smoke: [0.2267, 0.3267], reference: [0.7269, 0.8423]}}
claims:
  - {says: 'Collisions: DDPG > TD3 > DDPG-3C (§5.1, Table 4)', metric: collision_rate, descending: [ddpg, td3, ddpg3c]}
  - {says: 'Coverage: DDPG-3C > TD3 > DDPG (§5.1, Table 4)', metric: coverage, descending: [ddpg3c, td3, ddpg]}
# A yardstick of what a hand-written controller reaches on the same episodes (not the paper's).
scripted: [{policy: lawnmower, task: search, episodes: 10000}]
