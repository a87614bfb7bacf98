# Table 4 (paper §5.1): search-stage evaluation over 10,000 episodes.
reproduces: {paper: Table 4, section: '5.1', what: 'Search stage: collisions of 10,000 episodes and mean coverage'}
needs: [{task: search, algorithms: [ddpg, td3, ddpg3c]}]
checks:
  - {row: ddpg, metric: collision_rate, paper: 0.0543}
  - {row: td3, metric: collision_rate, paper: 0.0461}
  - {row: ddpg3c, metric: collision_rate, paper: 0.0349}
  - {row: ddpg, metric: coverage, paper: 0.8792}
  - {row: td3, metric: coverage, paper: 0.8914}
  - {row: ddpg3c, metric: coverage, paper: 0.9017}
claims:
  - {says: 'Collisions: DDPG > TD3 > DDPG-3C (§5.1, Table 4)', metric: collision_rate, descending: [ddpg, td3, ddpg3c]}
  - {says: 'Coverage: DDPG-3C > TD3 > DDPG (§5.1, Table 4)', metric: coverage, descending: [ddpg3c, td3, ddpg]}
# A yardstick of what a hand-written controller reaches on the same episodes (not the paper's).
scripted: [{policy: lawnmower, task: search, episodes: 10000}]
