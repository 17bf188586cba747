name: four_static
description: Three cylinders and a square box in a 6 x 6 m room (the paper's Fig. 16)
dt_s: 0.2
max_steps: 500
room: {width_m: 6.0, height_m: 6.0, wall_thickness_m: 0.1}
robot: {model: turtlebot2, start: [0.8, 0.8, 0.785]}
goal: {position: [5.2, 5.2], tolerance_m: 0.3}
lidar: {beams: 360, range_min_m: 0.15, range_max_m: 12.0, noise_std_m: 0.01}
odometry: {alpha: [0.05, 0.01, 0.05, 0.01]}
obstacles:
  # On the diagonal from start to goal, so the straight line is blocked twice.
  - {type: cylinder, center: [2.1, 2.0], radius_m: 0.3}
  - {type: box, center: [3.5, 3.6], size_m: [0.6, 0.6], yaw_rad: 0.3}
  - {type: cylinder, center: [4.5, 4.3], radius_m: 0.25}
  - {type: cylinder, center: [1.4, 4.2], radius_m: 0.3}
