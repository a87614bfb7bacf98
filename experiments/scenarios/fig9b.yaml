# Figure 9d–f (paper §5.3): two-stage search and tracking, scenario 2.
task: whole_period
max_steps: 1000
uav: {position: [700, 700], velocity: [0, 0]}
target: {position: [100, 100], heading: 0.7853981633974483, speed: 30}    # π/4
obstacles: [[200, 80], [350, 200]]
