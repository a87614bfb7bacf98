# Figure 8 (paper §5.2): tracking-stage training curves, (a) EMA episode reward, (b) target Q.
reproduces: {paper: Figure 8, section: '5.2', what: 'Tracking stage: smoothed episode reward and target Q against env steps'}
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
  smoke:
    training: {steps: 2000, batch: 32, hidden: [16, 16], warmup: 500}
    evaluation: {episodes: 50}
    seeds: [0]
    why: Seconds, for CI and a first run; it checks that everything runs, not what it learns.
claims:
  - {says: 'Target Q: DDPG > TD3 > DDPG-3C, DDPG-3C "relatively lower" (§5.2, Figure 8b)', metric: final_q, descending: [ddpg, td3, ddpg3c]}
