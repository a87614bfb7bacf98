# Figure 7 (paper §5.1): search-stage training curves, (a) EMA episode reward, (b) target Q.
reproduces: {paper: Figure 7, section: '5.1', what: 'Search stage: smoothed episode reward and target Q against env steps'}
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
claims:
  - {says: 'Target Q: DDPG > TD3 > DDPG-3C, DDPG-3C "consistently lower" (§5.1, Figure 7b)', metric: final_q, descending: [ddpg, td3, ddpg3c]}
