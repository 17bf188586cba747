# activeslam_kobuki / activeslam_rplidar --config turtlebot2.yaml: every setting, with its
# default. Unknown keys are errors (file, line and key named). --device and --lcm-url on the
# command line override the file.
lcm_url: ""                   # empty: LCM's default ($LCM_DEFAULT_URL, else udpm://239.255.76.67:7667?ttl=0)
kobuki:
  device: /dev/kobuki         # the udev rule's link (docs/turtlebot2.md)
  baud: 115200                # the Kobuki's rate
  wheel_base_m: 0.230         # track, from the Kobuki protocol specification
  tick_to_m: 0.000085292090497737556558  # 11.7 ticks per mm (wheel radius 0.035 m)
  yaw_source: encoders        # encoders | gyro: heading change from the inertial sensor's angle
  cmd_timeout_s: 0.5          # no CMD_VEL this long: the base is stopped
  max_v_mps: 0.7              # commands are clamped to the Kobuki's limits
  max_omega_radps: 3.14
  history_s: 2.0              # odometry kept to pair with scans
  max_extrapolation_s: 0.1    # a scan up to this far past the newest packet still gets ODOM
  odom_publish: with_scan     # with_scan: one ODOM per SCAN at its utime (what activeslam_robot
                              # needs) | every_packet: one per feedback packet, 50 Hz (monitoring)
  command_period_s: 0.02      # base control sent this often
  reconnect_period_s: 0.5     # a lost device is reopened this often
  feedback_timeout_s: 0.5     # no valid packet this long: the device is taken as lost
rplidar:
  device: /dev/rplidar
  baud: 115200                # the A2's rate
  motor_pwm: 660              # SET_MOTOR_PWM while scanning (1..1023; the SDK's default)
  beams: 360                  # beams per revolution in SCAN, counter-clockwise from -pi
  range_min_m: 0.15           # closer: -inf (REP-117)
  range_max_m: 12.0           # farther: +inf
  clockwise: true             # the RPLIDAR measures clockwise; false when mounted upside down
  min_nodes: 100              # a revolution with fewer nodes is dropped as partial
  frame_id: laser
  scan_timeout_s: 1.0         # no node this long: the scan is restarted, after two restarts the
                              # device is reopened
  reconnect_period_s: 0.5
  spin_up_s: 0.5              # between starting the motor and SCAN
channels:                     # LCM channel names (as in activeslam_robot's channels:)
  scan: SCAN
  odom: ODOM
  cmd_vel: CMD_VEL
  event: EVENT
