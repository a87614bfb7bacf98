# Figure 10c (paper §5.3): 13 obstacles "evenly distributed" and a target on a "predetermined
# trajectory"; the paper gives neither (SPEC §6). Choice made here: the 9 obstacles of 10b plus
# the 4 centres of its quadrants' inner squares, (250, 250), (250, 550), (550, 250), (550, 550),
# a 13-point lattice; the target's path is the simulator's own constant-speed bouncing motion
# from (400, 500) at heading 13π/16, the same as 10b. UAV at (760, 760) as in 10a.
task: whole_period
max_steps: 1000
uav: {position: [760, 760], velocity: [0, 0]}
target: {position: [400, 500], heading: 2.552544031041707, speed: 30}     # 13π/16
obstacles: [[100, 100], [100, 700], [700, 100], [700, 700], [400, 400],
            [400, 100], [100, 400], [700, 400], [400, 700],
            [250, 250], [250, 550], [550, 250], [550, 550]]
