# Model card of d3qn_goal: what the network expects and how it was made.
# Read by the C++ loader (src/policy/q_policy.cpp), which checks it against the network.
format: activeslam-policy-1
name: d3qn_goal
onnx: d3qn_goal.onnx
onnx_fnv1a64: "0x11ebc3dac461ceab"
algo: d3qn
reward: goal
reward_params:  # see README, Rewards
  collision_penalty: -10.0
  progress_weight: 2.0  # per metre closer
  arrival_bonus: 10.0
  step_cost: -0.01
observation:
  size: 362
  sectors: 72
  clip_range_m: 3.5
  stack: 5
  with_goal: true
  goal_distance_max_m: 8.0
  motion_compensated: true
  sensor: lidar
  layout: "[5 frames newest first] x [72 lidar sectors, sector 0 from -pi (behind), counter-clockwise, each the minimum range / clip_range_m in [0, 1]], older frames re-projected into the newest frame's robot pose + [goal distance / goal_distance_max_m clipped to 1, goal bearing / pi]"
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
  steps: 1500000  # states the student was distilled on
  episodes: 16249
  seed: 2
  wall_time_s: 1139  # distillation time
  world_seeds: "2^60 + seed * 10^9 + round * 10^8 + k, k = 0, 1, ..."
  settings: "{\"algo\": \"d3qn\", \"reward\": \"goal\", \"seed\": 1, \"total_steps\": 2400000, \"num_envs\": 16, \"collision_penalty\": -10.0, \"progress_weight\": 2.0, \"arrival_bonus\": 10.0, \"step_cost\": -0.01, \"clearance_safe_m\": 0.3, \"clearance_weight\": 5.0, \"person_clearance_safe_m\": 1.0, \"person_clearance_weight\": 0.0, \"collision_margin_m\": 0.0, \"person_margin_m\": 0.0, \"people_min\": 1, \"people_max\": 2, \"person_speed_max_mps\": 0.6, \"person_route_half_min_m\": 1.0, \"init_from\": \"\", \"sectors\": 72, \"stack\": 5, \"frame_offsets\": \"\", \"motion_compensated\": true, \"clip_range_m\": 3.5, \"sensor\": \"lidar\", \"hidden\": 128, \"conv_channels\": 0, \"stream_hidden\": 64, \"buffer_size\": 300000, \"batch_size\": 128, \"learning_rate\": 0.0005, \"gamma\": 0.99, \"n_step\": 3, \"quantiles\": 0, \"act_quantiles\": 0, \"reward_scale\": 0.1, \"learning_starts\": 5000, \"updates_per_vector_step\": 1, \"target_update_steps\": 4000, \"eps_start\": 1.0, \"eps_end\": 0.02, \"eps_fraction\": 0.15, \"max_grad_norm\": 10.0, \"log_every_updates\": 100, \"checkpoint_steps\": 100000, \"validate_steps\": 100000, \"validation_episodes\": 200, \"validation_people_max\": 1, \"lr_final_fraction\": 0.1, \"ema_decay\": 0.9995, \"replay_failures\": 0.3, \"replay_pool\": 2000, \"replay_max\": 3, \"replay_rewind_max\": 0, \"prioritized\": false, \"per_alpha\": 0.6, \"per_beta_start\": 0.4, \"keep_validated\": false, \"torch_threads\": 1}"
  selected: "distilled (tools/distill.py) from the mean Q-values of 2 networks: 6 rounds of 250000 states (round 0 driven by the teachers, then by the student), 3 epochs after each; the best round on 256 validation worlds from seed 2^61: round 5, score 0.965"
  distillation: "{\"teachers\": \"runs/shipped_goal_member1.pt,runs/shipped_goal_member2.pt\", \"teacher_weights\": \"\", \"student_hidden\": 128, \"student_stream_hidden\": 64, \"seed\": 2, \"rounds\": 6, \"steps_per_round\": 250000, \"num_envs\": 16, \"epsilon\": 0.03, \"epochs\": 3, \"batch_size\": 256, \"learning_rate\": 0.0002, \"lr_final_fraction\": 0.25, \"temperature\": 0.01, \"q_weight\": 1.0, \"validation_episodes\": 256, \"log_every_updates\": 100, \"out\": \"runs/distill_goal_h128_r6_s2\", \"torch_threads\": 1, \"progress\": false}"
  teachers:
    - file: "runs/shipped_goal_member1.pt"
      steps: 2100000
      imported: "member 1 of the 2 of models/d3qn_goal.onnx, fnv1a64 0xa3ed5e3df5cd0e1b, as committed in d0c52d0 (rebuilt by tools/import_onnx.py; its card says how it was made)"
      selected: "the best of the validation runs every 100000 steps: step 2100000, score 0.955 on 200 worlds from seed 2^61"
    - file: "runs/shipped_goal_member2.pt"
      steps: 2400000
      imported: "member 2 of the 2 of models/d3qn_goal.onnx, fnv1a64 0xa3ed5e3df5cd0e1b, as committed in d0c52d0 (rebuilt by tools/import_onnx.py; its card says how it was made)"
      selected: "the best of the validation runs every 100000 steps: step 2400000, score 0.970 on 200 worlds from seed 2^61"
  torch: "2.15.0+cu132"
export:
  opset: 17
  exporter: "torch.onnx.export, dynamo=False"
  graph: "plain MLP (Gemm, Relu); the dueling aggregation folded into the last layer"
  max_abs_diff_folded_vs_trained: 2.38e-07
evaluation:  # activeslam_policy_eval (C++, OpenCV DNN, ground-truth pose)
  episodes: 200
  seed_base: 4611686018427387904
  success_rate: 0.975
  collision_rate: 0.025
  timeout_rate: 0.0
  survival_rate: 0.975
  mean_steps: 84.565
  mean_min_clearance_m: 0.36083940230309963
  worlds: "{\"people_max\": 1, \"people_min\": 0, \"static_max\": 7, \"static_min\": 2}"
  command: "build/activeslam_policy_eval --model models/d3qn_goal.onnx --episodes 200"
