# Figure 10a (paper §5.3): 5 obstacles.
# Paper fault (SPEC §6): the paper starts the UAV at (700, 700), the centre of an obstacle.
# That start is refused (see fig10a-paper-start.yaml); this scenario moves it to (760, 760).
task: whole_period
max_steps: 1000
uav: {position: [760, 760], velocity: [0, 0]}
target: {position: [400, 500], heading: 3.3379421944391554, speed: 30}    # 17π/16
obstacles: [[100, 100], [100, 700], [700, 100], [700, 700], [400, 400]]
