# Figure 9a–c (paper §5.3): two-stage search and tracking, scenario 1.
# The paper gives the UAV "a random initial angle and an initial speed of 0": at rest, the angle
# has no effect.
task: whole_period
max_steps: 1000
uav: {position: [700, 700], velocity: [0, 0]}
target: {position: [100, 100], heading: 0.39269908169872414, speed: 30}   # π/8
obstacles: [[200, 200], [400, 400]]
