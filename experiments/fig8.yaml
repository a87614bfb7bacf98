# Figure 8 (paper §5.2): tracking-stage training curves, (a) EMA episode reward, (b) target Q.
reproduces: {paper: Figure 8, section: '5.2', what: 'Tracking stage: smoothed episode reward and target Q against env steps'}
needs: [{task: tracking, algorithms: [ddpg, td3, ddpg3c]}]
claims:
  - {says: 'Target Q: DDPG > TD3 > DDPG-3C, DDPG-3C "relatively lower" (§5.2, Figure 8b)', metric: final_q, descending: [ddpg, td3, ddpg3c]}
