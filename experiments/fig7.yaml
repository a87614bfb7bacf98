# Figure 7 (paper §5.1): search-stage training curves, (a) EMA episode reward, (b) target Q.
reproduces: {paper: Figure 7, section: '5.1', what: 'Search stage: smoothed episode reward and target Q against env steps'}
needs: [{task: search, algorithms: [ddpg, td3, ddpg3c]}]
claims:
  - {says: 'Target Q: DDPG > TD3 > DDPG-3C, DDPG-3C "consistently lower" (§5.1, Figure 7b)', metric: final_q, descending: [ddpg, td3, ddpg3c]}
