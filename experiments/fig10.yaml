# Figure 10 (paper §5.3): two-stage search and tracking among 5, 9 and 13 obstacles.
reproduces: {paper: Figure 10, section: '5.3', what: 'Two-stage DDPG-3C trajectories with 5, 9 and 13 obstacles'}
needs:
  - {task: search, algorithms: [ddpg3c]}
  - {task: tracking, algorithms: [ddpg3c]}
whole_period: {algorithm: ddpg3c, methods: [two_stage]}
training: {steps: 7000000, batch: 1024, hidden: [400, 300], warmup: 10000}
evaluation: {episodes: 10000, seed: 0}
seeds: [0]
profiles:
  paper: {}
  reference:
    training:
      steps: {search: 240000, tracking: 400000}
      gamma: {search: 0.99, tracking: 0.95}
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
  smoke:
    training: {steps: 2000, batch: 32, hidden: [16, 16], warmup: 500}
    evaluation: {episodes: 50}
    seeds: [0]
    why: Seconds, for CI and a first run; it checks that everything runs, not what it learns.
scenarios: [scenarios/fig10a.yaml, scenarios/fig10b.yaml, scenarios/fig10c.yaml]
faults:
  - fault: >-
      Figure 10 starts the UAV at (700, 700), the centre of an obstacle in 10a and 10b (SPEC §6);
      scenarios/fig10a-paper-start.yaml keeps that start and is refused, naming `uav.position`.
    choice: The UAV starts at (760, 760), 35 m clear of that obstacle and 40 m from the walls.
  - fault: >-
      Figure 10c's 13 "evenly distributed" obstacles and the target's "predetermined trajectory"
      are not given (SPEC §6).
    choice: >-
      The 9 obstacles of 10b plus (250, 250), (250, 550), (550, 250), (550, 550); the target
      bounces at constant speed from (400, 500) at heading 13π/16 (scenarios/fig10c.yaml).
