# Figure 10 (paper §5.3): two-stage search and tracking among 5, 9 and 13 obstacles.
reproduces: {paper: Figure 10, section: '5.3', what: 'Two-stage DDPG-3C trajectories with 5, 9 and 13 obstacles'}
needs:
  - {task: search, algorithms: [ddpg3c]}
  - {task: tracking, algorithms: [ddpg3c]}
whole_period: {algorithm: ddpg3c, methods: [two_stage]}
# The item's own training seeds, under every profile: one run draws the figure.
seeds: [0]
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
