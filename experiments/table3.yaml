# Table 3 (paper §5.1): convergence reward and convergence step of the search stage.
reproduces: {paper: Table 3, section: '5.1', what: 'Search stage: convergence reward and convergence step (SPEC §5)'}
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
  # Checked against the text of §5.1 (see faults): DDPG-3C ~600 at ~2.8 M, TD3 ~560 at ~4 M, DDPG ~560 at ~7 M.
  # Paper-profile bands: ±15 % of the reward, ±50 % of the step.
  - {row: ddpg3c, metric: convergence_reward, paper: 600, bands: {paper: [510, 690], smoke: [-140.2, -76.8], reference: [310.5, 381.0]}}
  - {row: td3, metric: convergence_reward, paper: 560, bands: {paper: [476, 644], smoke: [-148.7, -82.5], reference: [238.2, 402.9]}}
  - {row: ddpg, metric: convergence_reward, paper: 560, bands: {paper: [476, 644], smoke: [-145.4, -80.2], reference: [98.2, 399.5]}}
  - {row: ddpg3c, metric: convergence_step, paper: 2800000, bands: {paper: [1400000, 4200000], smoke: [500.0, 3500.0], reference: [125639.1, 241623.8]}}
  - {row: td3, metric: convergence_step, paper: 4000000, bands: {paper: [2000000, 6000000], smoke: [500.0, 3500.0], reference: [146750.5, 252999.9]}}
  - {row: ddpg, metric: convergence_step, paper: 7000000, bands: {paper: [3500000, 7000000], smoke: [368.0, 3280.0], reference: [158093.8, 266156.2]}}
faults:
  - fault: >-
      Table 3 prints DDPG ~600 at ~2.8 M, TD3 ~560 at ~4 M and DDPG-3C ~560 at ~7 M, but the text
      of §5.1 gives DDPG-3C ~600 reached fastest and DDPG slowest at ~7 M: the DDPG and DDPG-3C
      rows look swapped (SPEC §6).
    choice: The checks follow the text, which agrees with the paper's claim; the report shows both.
