# The field's learners beside the paper's (issue 50): Stable-Baselines3's TD3, DDPG and SAC on
# the tracking task of a profile's world, trained outside repro by python/peers/sb3_peers.py (torch,
# not bit-exact across CPUs) and adopted by `repro peers`, which evaluates each final actor on
# the profile's episodes (bit-exact) and locks it in results/sb3/ (a peers manifest's store is
# named by its file). Not a paper table: the reference's REPORT.md reads the store for its
# section "The field's learners".
#
# Each learner's settings are SB3's keyword arguments. TD3's and DDPG's are the reference's
# own, field by field (a test holds them to the reference profile's training spec); what cannot
# match is in docs/CHOICES.md ("The field's learners"). SAC keeps SB3's defaults but for the
# reference's γ and networks.
# The reference's Table 6 runs of the task: the peers are trained in their world and evaluated
# on their episodes.
profile: reference
beside: table6
task: tracking
steps: 400000
seeds: [0, 1, 2, 3, 4]
# The rule's equivalence margins, as fractions (docs/LEARNING.md, "The field's learners",
# written before the runs): a learner is held to its peer on these metrics.
margins: {tracking_success: 0.05, collision_rate: 0.02}
learners:
  td3:
    library: stable-baselines3
    class: TD3
    settings:
      learning_rate: 0.001
      buffer_size: 1000000
      learning_starts: 10000
      batch_size: 256
      tau: 0.005
      gamma: 0.95
      train_freq: 1
      gradient_steps: 1
      policy_delay: 2
      target_policy_noise: 0.2
      target_noise_clip: 0.5
      action_noise_sigma: 0.1
      net_arch: [64, 64]
  ddpg:
    library: stable-baselines3
    class: DDPG
    settings:
      learning_rate: 0.001
      buffer_size: 1000000
      learning_starts: 10000
      batch_size: 256
      tau: 0.005
      gamma: 0.95
      train_freq: 1
      gradient_steps: 1
      action_noise_sigma: 0.1
      net_arch: [64, 64]
  sac:
    library: stable-baselines3
    class: SAC
    settings:
      gamma: 0.95
      net_arch: [64, 64]
