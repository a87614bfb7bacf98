# Table 6 (paper §5.2): tracking-stage evaluation over 10,000 episodes.
reproduces: {paper: Table 6, section: '5.2', what: 'Tracking stage: collisions and tracking successes of 10,000 episodes'}
needs: [{task: tracking, algorithms: [ddpg, td3, ddpg3c]}]
checks:
  - {row: ddpg, metric: collision_rate, paper: 0.0316}
  - {row: td3, metric: collision_rate, paper: 0.0274}
  - {row: ddpg3c, metric: collision_rate, paper: 0.0189}
  - {row: ddpg, metric: tracking_success, paper: 0.9357}
  - {row: td3, metric: tracking_success, paper: 0.9397}
  - {row: ddpg3c, metric: tracking_success, paper: 0.9512}
  # Table 6 read with Table 7's criterion (within 20 m for 10 consecutive steps at some point):
  # the paper never defines Table 6's success (SPEC §5); the strict reading above is the goal.
  - {row: ddpg, metric: reached_safely, paper: 0.9357}
  - {row: td3, metric: reached_safely, paper: 0.9397}
  - {row: ddpg3c, metric: reached_safely, paper: 0.9512}
claims:
  - {says: 'Collisions: DDPG > TD3 > DDPG-3C (§5.2, Table 6)', metric: collision_rate, descending: [ddpg, td3, ddpg3c]}
  - {says: 'Tracking success: DDPG-3C > TD3 > DDPG (§5.2, Table 6)', metric: tracking_success, descending: [ddpg3c, td3, ddpg]}
# A yardstick of what a hand-written controller reaches on the same episodes (not the paper's).
scripted: [{policy: pursuit, task: tracking, episodes: 10000}]
