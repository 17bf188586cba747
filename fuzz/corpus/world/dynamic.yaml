name: dynamic
description: Two static obstacles and one person walking across the robot's way in a 7 x 6 m room (the paper's Fig. 17)
dt_s: 0.2
max_steps: 500
room: {width_m: 7.0, height_m: 6.0, wall_thickness_m: 0.1}
robot: {model: turtlebot2, start: [0.8, 3.0, 0.0]}
goal: {position: [6.2, 3.0], tolerance_m: 0.3}
lidar: {beams: 360, range_min_m: 0.15, range_max_m: 12.0, noise_std_m: 0.01}
odometry: {alpha: [0.05, 0.01, 0.05, 0.01]}
obstacles:
  - {type: cylinder, center: [2.2, 3.2], radius_m: 0.3}
  - {type: box, center: [5.0, 2.7], size_m: [0.6, 0.6], yaw_rad: 0.0}
  # Crosses the start-goal line at x = 3.6, back and forth at walking pace.
  - {type: person, radius_m: 0.25, speed_mps: 0.6, path: [[3.6, 0.8], [3.6, 5.2]], mode: pingpong}
