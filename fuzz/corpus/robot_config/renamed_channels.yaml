lcm_url: memq://
lidar_mount: [0.1, -0.02, 3.14159]
planner: {mode: hybrid, model: ../models/d3qn_avoid.onnx}
slam: {config: slam.yaml, particles: 5, seed: 42, map_rate_hz: 0}
channels: {scan: base_scan, odom: odom, cmd_vel: cmd_vel, goal: move_base_simple/goal}
