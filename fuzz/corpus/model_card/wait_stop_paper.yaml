# Model card of wait_stop_paper: what the network expects and how it was made.
# Read by the C++ loader (src/policy/q_policy.cpp), which checks it against the network.
format: activeslam-policy-1
name: wait_stop_paper
onnx: wait_stop_paper.onnx
onnx_fnv1a64: "0x1f5db1991498cac9"
algo: d3qn
reward: paper
reward_params:  # see README, Rewards
  collision_penalty: -10.0
  per_step: "v cos(omega) dt"
  max_steps: 500
observation:
  size: 8
  sectors: 8
  clip_range_m: 3.5
  stack: 1
  with_goal: false
  goal_distance_max_m: 8.0
  motion_compensated: false
  sensor: lidar
  layout: "[1 frames newest first] x [8 lidar sectors, sector 0 from -pi (behind), counter-clockwise, each the minimum range / clip_range_m in [0, 1]]"
actions:  # [v_mps, omega_radps], index = network output
  - [0.4, 0.5235987755982988]
  - [0.4, 0.2617993877991494]
  - [0.4, 0.0]
  - [0.4, -0.2617993877991494]
  - [0.4, -0.5235987755982988]
  - [0.2, 0.5235987755982988]
  - [0.2, 0.2617993877991494]
  - [0.2, 0.0]
  - [0.2, -0.2617993877991494]
  - [0.2, -0.5235987755982988]
  - [0.0, 0.0]
  - [0.0, 0.7853981633974483]
  - [0.0, -0.7853981633974483]
outputs: 13
training:
  steps: 0
  episodes: 0
  seed: 1
  wall_time_s: 0  # training time up to this network
  world_seeds: "1 * 10^9 + k, k = 0, 1, ..."
  settings: "{\"algo\": \"d3qn\", \"reward\": \"paper\", \"seed\": 1, \"total_steps\": 2400000, \"num_envs\": 16, \"collision_penalty\": -10.0, \"progress_weight\": 2.0, \"arrival_bonus\": 10.0, \"step_cost\": -0.01, \"clearance_safe_m\": 0.3, \"clearance_weight\": 5.0, \"person_clearance_safe_m\": 1.0, \"person_clearance_weight\": 0.0, \"collision_margin_m\": 0.0, \"person_margin_m\": 0.0, \"people_min\": 1, \"people_max\": 2, \"person_speed_max_mps\": 0.6, \"person_route_half_min_m\": 1.0, \"sectors\": 8, \"stack\": 1, \"frame_offsets\": \"\", \"motion_compensated\": false, \"clip_range_m\": 3.5, \"sensor\": \"lidar\", \"actions\": \"wait\", \"hidden\": 8, \"conv_channels\": 0, \"stream_hidden\": 4, \"buffer_size\": 300000, \"batch_size\": 128, \"learning_rate\": 0.0005, \"gamma\": 0.99, \"n_step\": 3, \"reward_scale\": 0.1, \"learning_starts\": 5000, \"updates_per_vector_step\": 1, \"target_update_steps\": 4000, \"eps_start\": 1.0, \"eps_end\": 0.02, \"eps_fraction\": 0.15, \"max_grad_norm\": 10.0, \"log_every_updates\": 100, \"checkpoint_steps\": 100000, \"validate_steps\": 100000, \"validation_episodes\": 200, \"validation_people_max\": 1, \"lr_final_fraction\": 0.1, \"ema_decay\": 0.0, \"replay_failures\": 0.0, \"replay_pool\": 2000, \"replay_max\": 3, \"keep_validated\": false, \"torch_threads\": 1}"
  torch: "2.15.0+cu132"
export:
  opset: 17
  exporter: "torch.onnx.export, dynamo=False"
  graph: "plain MLP (Gemm, Relu); the dueling aggregation folded into the last layer"
  max_abs_diff_folded_vs_trained: 9.54e-07
