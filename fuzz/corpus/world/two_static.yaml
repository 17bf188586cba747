name: two_static
description: Two static cylinders between start and goal in a 6 x 6 m room (the paper's Fig. 15)
dt_s: 0.2
max_steps: 500
room: {width_m: 6.0, height_m: 6.0, wall_thickness_m: 0.1}
robot: {model: turtlebot2, start: [0.8, 3.0, 0.0]}
goal: {position: [5.2, 3.0], tolerance_m: 0.3}
lidar: {beams: 360, range_min_m: 0.15, range_max_m: 12.0, noise_std_m: 0.01}
odometry: {alpha: [0.05, 0.01, 0.05, 0.01]}
obstacles:
  - {type: cylinder, center: [2.3, 3.1], radius_m: 0.35}
  - {type: cylinder, center: [3.9, 2.8], radius_m: 0.35}
