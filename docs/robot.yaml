# activeslam_robot --config robot.yaml: every setting, with its default. Unknown keys are
# errors (file, line and key named); relative paths are taken from this file's folder.
lcm_url: "udpm://239.255.76.67:7667?ttl=0"  # where the drivers publish SCAN and ODOM; ttl=0
                                            # keeps every packet on this machine
control_rate_hz: 5.0       # CMD_VEL on wall-clock time (the policy's 0.2 s period), <= 100
stale_timeout_s: 0.4       # SCAN or ODOM older than this: zero velocity (sent when it passes)
                           # until fresh again; two control periods
plan_timeout_s: 1.0        # the planner's last decision older than this (SLAM or the
                           # planner stuck): zero velocity while it lasts
lidar_mount: [0.0, 0.0, 0.0]   # X_RL: the lidar in base_link, [x_m, y_m, yaw_rad] (REP-103)
start_pose: [0.0, 0.0, 0.0]    # X_MR at start, defining the map frame, unless a driver sends
                               # INITIAL_POSE before the first SCAN (only the first counts)
limits:
  max_v_mps: 0.4           # |v|, m/s (the paper's top speed; a Kobuki does 0.7): classical and goal_seeker
                           # plan within these; the safety filter clamps the networks' action tables
  max_omega_radps: 1.0     # |omega|, rad/s
  max_accel_mps2: 1.0      # |dv/dt|, m/s^2, speeding up and slowing down
  max_alpha_radps2: 3.0    # |domega/dt|, rad/s^2
safety:
  robot_radius_m: 0.177    # the footprint (Kobuki base), at most 2 m: the safety filter and every planner
  stop_distance_m: 0.15    # never drive toward a return this close to the footprint
  goal_tolerance_m: 0.3    # this close to the goal: arrived, stand still until a new GOAL
planner:
  mode: classical          # classical (the default) | d3qn | hybrid | goal_seeker | explore (no goal, docs/exploration.md)
  model: ""                # d3qn and hybrid: models/NAME.onnx, its card, a path, or a NAME;
                           # empty: the mode's default (d3qn_goal for d3qn, d3qn_avoid for hybrid)
  explore:                 # --mode explore (docs/exploration.md)
    strategy: information  # information (gain, travel, pose uncertainty) | nearest (explore_lite's)
    drive: classical       # what reaches each viewpoint: classical | hybrid
    return_home: false     # drive back to the start once nothing is left to explore
    config: ""             # the utility's weights (docs/explore.yaml lists every key); empty: defaults
slam:
  config: ""               # FastSLAM settings (docs/slam.yaml lists every key); empty: defaults
                           # (30 particles)
  particles: 30            # over the file's; 1..1000 (the control cycle's p99 is ~20 ms at 30)
  seed: 1                  # the particle filter's
  map_rate_hz: 1.0         # MAP publishing rate, 0: never
map:
  dir: robot_map           # map.pgm, map.yaml, map.png and trajectory.tum (--map-out overrides)
  save_period_s: 10.0      # saved this often while running, and on SIGINT/SIGTERM
channels:                  # LCM channel names, if the drivers use others (all distinct)
  scan: SCAN               # laser_scan_t, driver -> here
  odom: ODOM               # odometry_t, driver -> here, same utime as its SCAN
  cmd_vel: CMD_VEL         # velocity_command_t, here -> driver
  initial_pose: INITIAL_POSE  # pose_estimate_t, driver -> here (optional, before the first SCAN)
  goal: GOAL               # goal_t, user -> here
  pose: POSE               # pose_estimate_t, here -> monitoring
  map: MAP                 # occupancy_grid_t, here -> monitoring
  policy: POLICY           # policy_decision_t, here -> monitoring
  event: EVENT             # episode_event_t, here -> monitoring
