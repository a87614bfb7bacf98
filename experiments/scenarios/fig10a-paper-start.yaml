# Figure 10a exactly as printed: the UAV starts at (700, 700), inside obstacle 3.
# `repro rollout --scenario` refuses this file, naming `uav.position`; kept to show the fault.
task: whole_period
max_steps: 1000
uav: {position: [700, 700], velocity: [0, 0]}
target: {position: [400, 500], heading: 3.3379421944391554, speed: 30}    # 17π/16
obstacles: [[100, 100], [100, 700], [700, 100], [700, 700], [400, 400]]
