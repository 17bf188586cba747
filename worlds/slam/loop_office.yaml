name: loop_office
description: A 22 x 16 m floor, a 3 m corridor round a block of two rooms (doors onto the corridor and between the rooms), pillars, shelves and desks; built for SLAM datasets, a 64 m loop round the block returns to the start
dt_s: 0.2
max_steps: 2000
room: {width_m: 22.0, height_m: 16.0, wall_thickness_m: 0.1}
walls:
  # The block [3, 19] x [3, 13]: south side, doors at x = 6.0-7.2 and 14.0-15.2.
  - {from: [3.0, 3.0], to: [6.0, 3.0]}
  - {from: [7.2, 3.0], to: [14.0, 3.0]}
  - {from: [15.2, 3.0], to: [19.0, 3.0]}
  # East side, a door at y = 9.0-10.2.
  - {from: [19.0, 3.0], to: [19.0, 9.0]}
  - {from: [19.0, 10.2], to: [19.0, 13.0]}
  # North side, a door at x = 8.0-9.2.
  - {from: [19.0, 13.0], to: [9.2, 13.0]}
  - {from: [8.0, 13.0], to: [3.0, 13.0]}
  # West side, solid.
  - {from: [3.0, 13.0], to: [3.0, 3.0]}
  # Between the two rooms at x = 11, a door at y = 7.5-8.7.
  - {from: [11.0, 3.0], to: [11.0, 7.5]}
  - {from: [11.0, 8.7], to: [11.0, 13.0]}
robot: {model: turtlebot2, start: [1.5, 1.5, 0.0]}
goal: {position: [20.5, 14.5], tolerance_m: 0.3}
lidar: {beams: 360, range_min_m: 0.15, range_max_m: 12.0, noise_std_m: 0.01}
odometry: {alpha: [0.05, 0.01, 0.05, 0.01]}
obstacles:
  # Corridor clutter, at least 0.7 m from the loop's centre line (1.5 m from the outer walls).
  - {type: cylinder, center: [5.0, 0.5], radius_m: 0.25}
  - {type: cylinder, center: [12.0, 2.5], radius_m: 0.2}
  - {type: box, center: [17.0, 0.35], size_m: [1.2, 0.5]}
  - {type: box, center: [21.6, 6.0], size_m: [0.6, 1.5]}
  - {type: cylinder, center: [19.6, 11.0], radius_m: 0.2}
  - {type: box, center: [10.0, 15.6], size_m: [2.0, 0.5]}
  - {type: cylinder, center: [15.0, 13.5], radius_m: 0.2}
  - {type: cylinder, center: [5.0, 15.5], radius_m: 0.25}
  - {type: box, center: [0.4, 8.0], size_m: [0.5, 1.6]}
  - {type: cylinder, center: [2.5, 5.0], radius_m: 0.2}
  # Desks and a pillar in the rooms.
  - {type: box, center: [7.0, 8.0], size_m: [1.5, 0.8]}
  - {type: box, center: [15.0, 9.0], size_m: [1.0, 1.0], yaw_rad: 0.3}
  - {type: cylinder, center: [13.0, 5.0], radius_m: 0.3}
