# Model card of d3qn_camera: what the network expects and how it was made.
# Read by the C++ loader (src/policy/q_policy.cpp), which checks it against the network.
format: activeslam-policy-1
name: d3qn_camera
onnx: d3qn_camera.onnx
onnx_fnv1a64: "0xf03a7c403d5d752a"
algo: d3qn
reward: goal
reward_params:  # see README, Rewards
  collision_penalty: -10.0
  progress_weight: 2.0  # per metre closer
  arrival_bonus: 10.0
  step_cost: -0.01
observation:
  size: 218
  sectors: 72
  clip_range_m: 3.5
  stack: 3
  with_goal: true
  goal_distance_max_m: 8.0
  motion_compensated: true
  sensor: camera
  layout: "[3 frames newest first] x [72 camera pseudo-scan (57 deg ahead; unseen sectors read 1) sectors, sector 0 from -pi (behind), counter-clockwise, each the minimum range / clip_range_m in [0, 1]], older frames re-projected into the newest frame's robot pose + [goal distance / goal_distance_max_m clipped to 1, goal bearing / pi]"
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
outputs: 10
training:
  steps: 1100000
  episodes: 20597
  seed: 1
  wall_time_s: 1847  # training time up to this network
  selected: "the best of the validation runs every 100000 steps: step 1100000, score 0.790 on 200 worlds from seed 2^61"
  world_seeds: "1 * 10^9 + k, k = 0, 1, ..."
  settings: "{\"algo\": \"d3qn\", \"reward\": \"goal\", \"seed\": 1, \"total_steps\": 2400000, \"num_envs\": 16, \"collision_penalty\": -10.0, \"progress_weight\": 2.0, \"arrival_bonus\": 10.0, \"step_cost\": -0.01, \"clearance_safe_m\": 0.3, \"clearance_weight\": 5.0, \"collision_margin_m\": 0.0, \"people_min\": 1, \"people_max\": 2, \"person_speed_max_mps\": 0.6, \"init_from\": \"\", \"sectors\": 72, \"stack\": 3, \"motion_compensated\": true, \"sensor\": \"camera\", \"hidden\": 256, \"stream_hidden\": 128, \"buffer_size\": 300000, \"batch_size\": 128, \"learning_rate\": 0.0005, \"gamma\": 0.99, \"n_step\": 3, \"reward_scale\": 0.1, \"learning_starts\": 5000, \"updates_per_vector_step\": 1, \"target_update_steps\": 4000, \"eps_start\": 1.0, \"eps_end\": 0.02, \"eps_fraction\": 0.15, \"max_grad_norm\": 10.0, \"log_every_updates\": 100, \"checkpoint_steps\": 100000, \"validate_steps\": 100000, \"validation_episodes\": 200, \"validation_people_max\": 1, \"lr_final_fraction\": 0.1, \"prioritized\": false, \"per_alpha\": 0.6, \"per_beta_start\": 0.4, \"torch_threads\": 1}"
  torch: "2.15.0+cu132"
export:
  opset: 17
  exporter: "torch.onnx.export, dynamo=False"
  graph: "plain MLP (Gemm, Relu); the dueling aggregation folded into the last layer"
  max_abs_diff_folded_vs_trained: 1.19e-07
evaluation:  # activeslam_policy_eval (C++, OpenCV DNN, ground-truth pose)
  episodes: 200
  seed_base: 4611686018427387904
  success_rate: 0.765
  collision_rate: 0.235
  timeout_rate: 0.0
  survival_rate: 0.765
  mean_steps: 63.735
  mean_min_clearance_m: 0.20220983274281024
  worlds: "{\"people_max\": 1, \"people_min\": 0, \"static_max\": 7, \"static_min\": 2}"
  command: "build/activeslam_policy_eval --model models/d3qn_camera.onnx --episodes 200"
