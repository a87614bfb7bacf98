# Table 7 (paper §5.3): two-stage against single-stage DDPG-3C over 20,000 whole-period episodes.
reproduces: {paper: Table 7, section: '5.3', what: 'Whole period: steps to find, steps to track and collision rate, two-stage vs single-stage'}
needs:
  - {task: search, algorithms: [ddpg3c]}
  - {task: tracking, algorithms: [ddpg3c]}
  - {task: single_stage, algorithms: [ddpg3c]}
whole_period: {algorithm: ddpg3c, methods: [two_stage, single_stage]}
# The item's own evaluation, under every profile that sets none.
evaluation: {episodes: 20000}
checks:
  - {row: two_stage, metric: steps_to_find, paper: 171.27}
  - {row: two_stage, metric: steps_to_track, paper: 354.54}
  - {row: two_stage, metric: collision_rate, paper: 0.0407}
  - {row: single_stage, metric: steps_to_find, paper: 313.78}
  - {row: single_stage, metric: steps_to_track, paper: 481.68}
  - {row: single_stage, metric: collision_rate, paper: 0.0451}
claims:
  - {says: 'Two-stage finds the target sooner than single-stage (§5.3, Table 7)', metric: steps_to_find, descending: [single_stage, two_stage]}
  - {says: 'Two-stage tracks the target sooner than single-stage (§5.3, Table 7)', metric: steps_to_track, descending: [single_stage, two_stage]}
  - {says: 'Two-stage collides less than single-stage (§5.3, Table 7)', metric: collision_rate, descending: [single_stage, two_stage]}
# A yardstick of what a hand-written controller reaches on the same episodes (not the paper's).
scripted: [{policy: two_stage_scripted, task: whole_period, episodes: 20000}]
