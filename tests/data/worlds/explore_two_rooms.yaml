name: explore_two_rooms
description: Two 2.5 x 3 m rooms joined by a 0.9 m door, a box in the second; no goal (explore mode)
dt_s: 0.2
lidar: {beams: 360, range_min_m: 0.15, range_max_m: 12.0, noise_std_m: 0.01}
odometry: {alpha: [0.05, 0.01, 0.05, 0.01]}
max_steps: 500
room: {width_m: 5.0, height_m: 3.0, wall_thickness_m: 0.1}
walls:
  # The dividing wall at x = 2.5, with the door between y = 1.8 and 2.7.
  - {from: [2.5, 0.0], to: [2.5, 1.8]}
  - {from: [2.5, 2.7], to: [2.5, 3.0]}
robot: {model: turtlebot2, start: [0.8, 0.8, 0.0]}
obstacles:
  - {type: box, center: [3.8, 1.0], size_m: [0.6, 0.6]}
