name: office_two_rooms
description: Two 4 x 5 m rooms joined by a 1.0 m door; a person walks across the second room
dt_s: 0.2
lidar: {beams: 360, range_min_m: 0.15, range_max_m: 12.0, noise_std_m: 0.01}
odometry: {alpha: [0.05, 0.01, 0.05, 0.01]}
max_steps: 600
room: {width_m: 8.0, height_m: 5.0, wall_thickness_m: 0.1}
walls:
  # The dividing wall at x = 4, with the door between y = 2.0 and 3.0.
  - {from: [4.0, 0.0], to: [4.0, 2.0]}
  - {from: [4.0, 3.0], to: [4.0, 5.0]}
robot: {model: turtlebot2, start: [1.0, 1.0, 0.0]}
goal: {position: [7.0, 4.0], tolerance_m: 0.3}
obstacles:
  - {type: box, center: [2.0, 3.8], size_m: [1.2, 0.6]}
  - {type: cylinder, center: [6.2, 1.2], radius_m: 0.3}
  - {type: person, radius_m: 0.25, speed_mps: 0.5, path: [[5.2, 0.6], [5.2, 4.4]], mode: pingpong}
