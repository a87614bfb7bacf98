# Figure 10b (paper §5.3): 9 obstacles. UAV moved from (700, 700) to (760, 760), as in fig10a.
task: whole_period
max_steps: 1000
uav: {position: [760, 760], velocity: [0, 0]}
target: {position: [400, 500], heading: 2.552544031041707, speed: 30}     # 13π/16
obstacles: [[100, 100], [100, 700], [700, 100], [700, 700], [400, 400],
            [400, 100], [100, 400], [700, 400], [400, 700]]
