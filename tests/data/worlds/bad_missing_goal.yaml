# expect: goal: missing, and --mode classical drives to it \(--mode explore needs none\)
name: bad
dt_s: 0.2
room: {width_m: 6.0, height_m: 6.0, wall_thickness_m: 0.1}
robot: {model: turtlebot2, start: [0.8, 0.8, 0.785]}

lidar: {beams: 360, range_min_m: 0.15, range_max_m: 12.0, noise_std_m: 0.01}
obstacles:
  - {type: cylinder, center: [2.0, 2.5], radius_m: 0.25}
