# Figure 9 (paper §5.3): two-stage search and tracking from two fixed starts.
reproduces: {paper: Figure 9, section: '5.3', what: 'Two-stage DDPG-3C trajectories, scenarios 1 and 2, three snapshots each'}
needs:
  - {task: search, algorithms: [ddpg3c]}
  - {task: tracking, algorithms: [ddpg3c]}
whole_period: {algorithm: ddpg3c, methods: [two_stage]}
# The item's own training seeds, under every profile: one run draws the figure.
seeds: [0]
scenarios: [scenarios/fig9a.yaml, scenarios/fig9b.yaml]
