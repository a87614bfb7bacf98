# Table 3 (paper §5.1): convergence reward and convergence step of the search stage.
reproduces: {paper: Table 3, section: '5.1', what: 'Search stage: convergence reward and convergence step (SPEC §5)'}
needs: [{task: search, algorithms: [ddpg, td3, ddpg3c]}]
checks:
  # Checked against the text of §5.1 (see faults): DDPG-3C ~600 at ~2.8 M, TD3 ~560 at ~4 M, DDPG ~560 at ~7 M.
  - {row: ddpg3c, metric: convergence_reward, paper: 600}
  - {row: td3, metric: convergence_reward, paper: 560}
  - {row: ddpg, metric: convergence_reward, paper: 560}
  - {row: ddpg3c, metric: convergence_step, paper: 2800000}
  - {row: td3, metric: convergence_step, paper: 4000000}
  - {row: ddpg, metric: convergence_step, paper: 7000000}
# §5.1: "the DDPG-3C model ... stabilizes at approximately 600 ... the traditional DDPG model
# ... reaches a lower peak reward of around 560 ... the TD3 model ... stabilizes at a reward of
# approximately 560". TD3 against DDPG is no claim (both ~560): two orders, not one of three.
claims:
  - {says: 'Search reward: DDPG-3C > TD3 (§5.1: ~600 against ~560)', metric: convergence_reward, descending: [ddpg3c, td3]}
  - {says: 'Search reward: DDPG-3C > DDPG (§5.1: ~600 against ~560)', metric: convergence_reward, descending: [ddpg3c, ddpg]}
faults:
  - fault: >-
      Table 3 prints DDPG ~600 at ~2.8 M, TD3 ~560 at ~4 M and DDPG-3C ~560 at ~7 M, but the text
      of §5.1 gives DDPG-3C ~600 reached fastest and DDPG slowest at ~7 M: the DDPG and DDPG-3C
      rows look swapped (SPEC §6).
    choice: The checks follow the text, which agrees with the paper's claim; the report shows both.
