# Table 5 (paper §5.2): convergence reward and convergence step of the tracking stage.
reproduces: {paper: Table 5, section: '5.2', what: 'Tracking stage: convergence reward and convergence step (SPEC §5)'}
needs: [{task: tracking, algorithms: [ddpg, td3, ddpg3c]}]
checks:
  # Checked against the text of §5.2 (see faults): DDPG-3C ~200 at ~3 M, TD3 ~180 at ~4 M, DDPG ~160 at ~7 M.
  - {row: ddpg3c, metric: convergence_reward, paper: 200}
  - {row: td3, metric: convergence_reward, paper: 180}
  - {row: ddpg, metric: convergence_reward, paper: 160}
  - {row: ddpg3c, metric: convergence_step, paper: 3000000}
  - {row: td3, metric: convergence_step, paper: 4000000}
  - {row: ddpg, metric: convergence_step, paper: 7000000}
# §5.2: "the DDPG-3C ... gain a higher reward of approximately 200. In contrast, the TD3 model
# ... with a reward of approximately 180, and the traditional DDPG model ... with a lower reward
# of roughly 160". Our rewards are on another scale under the reference (the cells cannot agree
# by design); their order is testable on any scale.
claims:
  - {says: 'Tracking reward: DDPG-3C > TD3 > DDPG (§5.2: ~200, ~180, ~160)', metric: convergence_reward, descending: [ddpg3c, td3, ddpg]}
faults:
  - fault: >-
      Table 5 prints DDPG ~200 at ~3 M and DDPG-3C ~160 at ~7 M, but the text of §5.2 gives
      DDPG-3C ~200 at ~3 M and DDPG ~160 at ~7 M: the rows look swapped (SPEC §6).
    choice: The checks follow the text; the report shows both.
