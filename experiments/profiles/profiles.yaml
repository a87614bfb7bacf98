# Every profile a manifest runs under, declared once (issue 36): a profile is the paper
# profile's settings with its departures, field by field (training, evaluation, world, seeds).
# `paper`, `reference` and `smoke` run on every item; an optional profile names its `items`,
# and the reference's report shows its tables beside its own, in this file's order. A
# manifest keeps only what is the item's own: what it reproduces, needs, checks and claims,
# and where the item differs from every profile (Table 7's 20,000 episodes, the one run of
# Figures 9-10). A profile may `extend` one declared above it: its training, evaluation, world
# and seeds are written over that one's, field by field (its items, why and chosen_on_seeds
# stay its own), so the reference world is written once. The checked cells' bands are data
# beside this file: bands/<profile>.yaml.
# docs/MANIFESTS.md documents every field; docs/CHOICES.md says why each profile departs.
paper:
  # Table 2 and §5: millions of steps at batch 1024 with 400-300 networks (SPEC §4).
  training: {steps: 7000000, batch: 1024, hidden: [400, 300], warmup: 10000}
  evaluation: {episodes: 10000, seed: 0}
  seeds: [0, 1, 2]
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
smoke:
  training: {steps: 2000, batch: 32, hidden: [16, 16], warmup: 500}
  evaluation: {episodes: 50}
  seeds: [0]
  why: Seconds, for CI and a first run; it checks that everything runs, not what it learns.
literal:
  items: [Table 5, Table 6, Table 7]
  training: {steps: 200000, batch: 256, hidden: [64, 64]}
  why: >-
    The paper's reading of Eq. 17 and 20 as printed: d in r_pro in metres, d_target
    normalized by the sensor's 200 m (SPEC's world), so that the report can say with numbers
    what the reference's two departures change. Same networks, batch and seeds as the
    reference; 200k steps, half the reference's tracking budget: in metres TD3 (64-64,
    seed 0) held the target in 0.0 % of episodes at each of 200k, 400k, 600k, 800k and 1M
    steps (issue 12's measurements, docs/LEARNING.md), and at the paper's 3.2 M (three runs,
    long-literal), so more steps would not change the table.
wide128:
  items: [Table 5, Table 6, Figure 8]
  extends: reference
  training: {steps: 400000, hidden: [128, 128], gamma: 0.95}
  seeds: {ddpg: [0], td3: [0], ddpg3c: [0, 1]}
  why: >-
    The reference with 128-128 networks (issue 22's width ladder, docs/LEARNING.md): the same
    world, γ, budget and batch, so that a difference from the reference is the networks'
    width alone; DDPG-3C on seeds 0 and 1, TD3 and DDPG on seed 0.
wide400:
  items: [Table 5, Table 6, Figure 8]
  extends: reference
  training: {steps: 400000, hidden: [400, 300], gamma: 0.95}
  seeds: {ddpg: [0], td3: [0], ddpg3c: [0, 1]}
  why: >-
    The reference with Table 2's 400-300 networks (issue 22's width ladder,
    docs/LEARNING.md): the paper's shape at the reference's world, γ, budget and batch
    (batch 256, not the paper's 1024; a DDPG-3C run costs 1.7 h on both cores of a
    quiet machine here, 3.2 h on one core beside another run); DDPG-3C
    on seeds 0 and 1, TD3 and DDPG on seed 0.
long-reference:
  items: [Table 5, Table 6, Figure 8]
  extends: reference
  training: {steps: 3200000, gamma: 0.95}
  seeds: {ddpg: [], td3: [], ddpg3c: [0, 1]}
  why: >-
    The reference at the paper's step budget (issue 34, docs/LEARNING.md): 3.2 M env steps,
    about Table 5's convergence step of DDPG-3C (~3 M), with the reference's world, gamma,
    64-64 networks and batch 256, so that a difference from the reference is the budget
    alone; DDPG-3C on seeds 0 and 1.
long-literal:
  items: [Table 5, Table 6, Figure 8]
  extends: literal
  training: {steps: 3200000}
  seeds: {ddpg: [], td3: [0], ddpg3c: [0, 1]}
  why: >-
    The literal reading (d in r_pro in metres, SPEC's world and gamma) at the paper's step
    budget (issue 34, docs/LEARNING.md): 3.2 M env steps, 16 times the literal profile's,
    to ask whether the paper's reward as printed learns to track given the paper's budget;
    DDPG-3C on seeds 0 and 1, TD3 on seed 0.
long-b1024:
  items: [Table 5, Table 6, Figure 8]
  extends: long-reference
  training: {batch: 1024}
  seeds: {ddpg: [], td3: [], ddpg3c: [0]}
  why: >-
    long-reference at the paper's batch 1024 (Table 2; about 4 times the work of an update
    at batch 256), DDPG-3C on seed 0 (issue 34).
