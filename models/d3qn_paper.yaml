# Model card of d3qn_paper: what the network expects and how it was made.
# Read by the C++ loader (src/policy/q_policy.cpp), which checks it against the network.
format: activeslam-policy-1
name: d3qn_paper
onnx: d3qn_paper.onnx
onnx_fnv1a64: "0x6ced32bc07e94753"
algo: d3qn
reward: paper
reward_params:  # see README, Rewards
  collision_penalty: -10.0
  per_step: "v cos(omega) dt"
  max_steps: 500
  collision_margin_m: 0.1  # training's collision detector fired this close to contact; the evaluation counts contact
observation:
  size: 360
  sectors: 72
  clip_range_m: 3.5
  stack: 5
  frame_offsets: [0, 1, 2, 4, 8]
  with_goal: false
  goal_distance_max_m: 8.0
  motion_compensated: true
  sensor: lidar
  layout: "[5 frames newest first, 0, 1, 2, 4, 8 steps back] x [72 lidar sectors, sector 0 from -pi (behind), counter-clockwise, each the minimum range / clip_range_m in [0, 1]], older frames re-projected into the newest frame's robot pose"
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
  steps: 750000  # states the student was distilled on
  episodes: 1564
  seed: 3
  wall_time_s: 1225  # distillation time
  world_seeds: "2^60 + seed * 10^9 + round * 10^8 + k, k = 0, 1, ..."
  selected: "distilled (tools/distill.py) from the mean Q-values of 3 networks: 4 rounds of 250000 states (round 0 driven by the teachers, then by the student), 2 epochs after each; the best round on 256 validation worlds from seed 2^61: round 2, score 0.980"
  distillation: "{\"teachers\": \"runs/distill_paper_7t_s1/best.pt,runs/distill_paper_7t_s2/best.pt,runs/shipped_paper.pt\", \"teacher_weights\": \"\", \"seed\": 3, \"rounds\": 4, \"steps_per_round\": 250000, \"num_envs\": 16, \"epsilon\": 0.03, \"epochs\": 2, \"batch_size\": 256, \"learning_rate\": 0.0002, \"lr_final_fraction\": 0.25, \"temperature\": 0.01, \"q_weight\": 1.0, \"validation_episodes\": 256, \"log_every_updates\": 100, \"out\": \"runs/distill_paper_students_s3\", \"torch_threads\": 1, \"progress\": false}"
  teachers:
    - file: "runs/distill_paper_7t_s1/best.pt"
      steps: 1000000  # states the student was distilled on
      episodes: 2108
      seed: 1
      wall_time_s: 755  # distillation time
      world_seeds: "2^60 + seed * 10^9 + round * 10^8 + k, k = 0, 1, ..."
      selected: "distilled (tools/distill.py) from the weighted mean Q-values (weights 5,1,1) of 3 networks: 4 rounds of 250000 states (round 0 driven by the teachers, then by the student), 2 epochs after each; the best round on 256 validation worlds from seed 2^61: round 3, score 0.980"
      distillation: "{\"teachers\": \"runs/shipped_paper.pt,runs/paper_conv16_pm1_s7/validated/online_2100000.pt,runs/paper_conv16_pm1_s8/validated/ema_2100000.pt\", \"teacher_weights\": \"5,1,1\", \"seed\": 1, \"rounds\": 4, \"steps_per_round\": 250000, \"num_envs\": 16, \"epsilon\": 0.03, \"epochs\": 2, \"batch_size\": 256, \"learning_rate\": 0.0002, \"lr_final_fraction\": 0.25, \"temperature\": 0.01, \"q_weight\": 1.0, \"validation_episodes\": 256, \"log_every_updates\": 100, \"out\": \"runs/distill_paper_7t_s1\", \"torch_threads\": 1, \"progress\": false}"
      teachers:
        - file: "runs/shipped_paper.pt"
          steps: 1000000
          imported: "models/d3qn_paper.onnx, fnv1a64 0x374466e9f877be2a, as committed in d31f658 (rebuilt by tools/import_onnx.py; its card says how it was made)"
          selected: "distilled (tools/distill.py) from the mean Q-values of 5 networks: 4 rounds of 250000 states (round 0 driven by the teachers, then by the student), 2 epochs after each; the best round on 256 validation worlds from seed 2^61: round 3, score 0.980"
        - file: "runs/paper_conv16_pm1_s7/validated/online_2100000.pt"
          steps: 2100000
          episodes: 8397
          seed: 7
          wall_time_s: 4399  # training time up to this network
          selected: "validated every 150000 steps on 128 worlds from seed 2^61 (best.pt: the best of them); this network: step 2100000, score 0.930"
          world_seeds: "7 * 10^9 + k, k = 0, 1, ..."
          settings: "{\"algo\": \"d3qn\", \"reward\": \"paper\", \"seed\": 7, \"total_steps\": 2100000, \"num_envs\": 16, \"collision_penalty\": -10.0, \"progress_weight\": 2.0, \"arrival_bonus\": 10.0, \"step_cost\": -0.01, \"clearance_safe_m\": 0.3, \"clearance_weight\": 5.0, \"person_clearance_safe_m\": 1.0, \"person_clearance_weight\": 0.0, \"collision_margin_m\": 0.1, \"person_margin_m\": 0.0, \"people_min\": 1, \"people_max\": 2, \"person_speed_max_mps\": 0.6, \"person_route_half_min_m\": 1.0, \"init_from\": \"\", \"sectors\": 72, \"stack\": 5, \"frame_offsets\": \"0,1,2,4,8\", \"motion_compensated\": true, \"clip_range_m\": 3.5, \"sensor\": \"lidar\", \"hidden\": 256, \"conv_channels\": 16, \"stream_hidden\": 128, \"buffer_size\": 300000, \"batch_size\": 128, \"learning_rate\": 0.0005, \"gamma\": 0.995, \"n_step\": 3, \"quantiles\": 0, \"act_quantiles\": 0, \"reward_scale\": 0.1, \"learning_starts\": 5000, \"updates_per_vector_step\": 1, \"target_update_steps\": 4000, \"eps_start\": 1.0, \"eps_end\": 0.02, \"eps_fraction\": 0.17, \"max_grad_norm\": 10.0, \"log_every_updates\": 100, \"checkpoint_steps\": 100000, \"validate_steps\": 150000, \"validation_episodes\": 128, \"validation_people_max\": 1, \"lr_final_fraction\": 0.1, \"ema_decay\": 0.9995, \"replay_failures\": 0.5, \"replay_pool\": 2000, \"replay_max\": 3, \"replay_rewind_max\": 0, \"prioritized\": false, \"per_alpha\": 0.6, \"per_beta_start\": 0.4, \"keep_validated\": true, \"torch_threads\": 1}"
        - file: "runs/paper_conv16_pm1_s8/validated/ema_2100000.pt"
          steps: 2100000
          episodes: 8496
          seed: 8
          wall_time_s: 4417  # training time up to this network
          selected: "validated every 150000 steps on 128 worlds from seed 2^61 (best.pt: the best of them); this network: step 2100000, score 0.898, the weights' moving average (decay 0.9995)"
          world_seeds: "8 * 10^9 + k, k = 0, 1, ..."
          settings: "{\"algo\": \"d3qn\", \"reward\": \"paper\", \"seed\": 8, \"total_steps\": 2100000, \"num_envs\": 16, \"collision_penalty\": -10.0, \"progress_weight\": 2.0, \"arrival_bonus\": 10.0, \"step_cost\": -0.01, \"clearance_safe_m\": 0.3, \"clearance_weight\": 5.0, \"person_clearance_safe_m\": 1.0, \"person_clearance_weight\": 0.0, \"collision_margin_m\": 0.1, \"person_margin_m\": 0.0, \"people_min\": 1, \"people_max\": 2, \"person_speed_max_mps\": 0.6, \"person_route_half_min_m\": 1.0, \"init_from\": \"\", \"sectors\": 72, \"stack\": 5, \"frame_offsets\": \"0,1,2,4,8\", \"motion_compensated\": true, \"clip_range_m\": 3.5, \"sensor\": \"lidar\", \"hidden\": 256, \"conv_channels\": 16, \"stream_hidden\": 128, \"buffer_size\": 300000, \"batch_size\": 128, \"learning_rate\": 0.0005, \"gamma\": 0.995, \"n_step\": 3, \"quantiles\": 0, \"act_quantiles\": 0, \"reward_scale\": 0.1, \"learning_starts\": 5000, \"updates_per_vector_step\": 1, \"target_update_steps\": 4000, \"eps_start\": 1.0, \"eps_end\": 0.02, \"eps_fraction\": 0.17, \"max_grad_norm\": 10.0, \"log_every_updates\": 100, \"checkpoint_steps\": 100000, \"validate_steps\": 150000, \"validation_episodes\": 128, \"validation_people_max\": 1, \"lr_final_fraction\": 0.1, \"ema_decay\": 0.9995, \"replay_failures\": 0.5, \"replay_pool\": 2000, \"replay_max\": 3, \"replay_rewind_max\": 0, \"prioritized\": false, \"per_alpha\": 0.6, \"per_beta_start\": 0.4, \"keep_validated\": true, \"torch_threads\": 1}"
    - file: "runs/distill_paper_7t_s2/best.pt"
      steps: 250000  # states the student was distilled on
      episodes: 532
      seed: 2
      wall_time_s: 148  # distillation time
      world_seeds: "2^60 + seed * 10^9 + round * 10^8 + k, k = 0, 1, ..."
      selected: "distilled (tools/distill.py) from the weighted mean Q-values (weights 5,1,1) of 3 networks: 4 rounds of 250000 states (round 0 driven by the teachers, then by the student), 2 epochs after each; the best round on 256 validation worlds from seed 2^61: round 0, score 0.977"
      distillation: "{\"teachers\": \"runs/shipped_paper.pt,runs/paper_conv16_pm1_s7/validated/online_2100000.pt,runs/paper_conv16_pm1_s8/validated/ema_2100000.pt\", \"teacher_weights\": \"5,1,1\", \"seed\": 2, \"rounds\": 4, \"steps_per_round\": 250000, \"num_envs\": 16, \"epsilon\": 0.03, \"epochs\": 2, \"batch_size\": 256, \"learning_rate\": 0.0002, \"lr_final_fraction\": 0.25, \"temperature\": 0.01, \"q_weight\": 1.0, \"validation_episodes\": 256, \"log_every_updates\": 100, \"out\": \"runs/distill_paper_7t_s2\", \"torch_threads\": 1, \"progress\": false}"
      teachers:
        - file: "runs/shipped_paper.pt"
          steps: 1000000
          imported: "models/d3qn_paper.onnx, fnv1a64 0x374466e9f877be2a, as committed in d31f658 (rebuilt by tools/import_onnx.py; its card says how it was made)"
          selected: "distilled (tools/distill.py) from the mean Q-values of 5 networks: 4 rounds of 250000 states (round 0 driven by the teachers, then by the student), 2 epochs after each; the best round on 256 validation worlds from seed 2^61: round 3, score 0.980"
        - file: "runs/paper_conv16_pm1_s7/validated/online_2100000.pt"
          steps: 2100000
          episodes: 8397
          seed: 7
          wall_time_s: 4399  # training time up to this network
          selected: "validated every 150000 steps on 128 worlds from seed 2^61 (best.pt: the best of them); this network: step 2100000, score 0.930"
          world_seeds: "7 * 10^9 + k, k = 0, 1, ..."
          settings: "{\"algo\": \"d3qn\", \"reward\": \"paper\", \"seed\": 7, \"total_steps\": 2100000, \"num_envs\": 16, \"collision_penalty\": -10.0, \"progress_weight\": 2.0, \"arrival_bonus\": 10.0, \"step_cost\": -0.01, \"clearance_safe_m\": 0.3, \"clearance_weight\": 5.0, \"person_clearance_safe_m\": 1.0, \"person_clearance_weight\": 0.0, \"collision_margin_m\": 0.1, \"person_margin_m\": 0.0, \"people_min\": 1, \"people_max\": 2, \"person_speed_max_mps\": 0.6, \"person_route_half_min_m\": 1.0, \"init_from\": \"\", \"sectors\": 72, \"stack\": 5, \"frame_offsets\": \"0,1,2,4,8\", \"motion_compensated\": true, \"clip_range_m\": 3.5, \"sensor\": \"lidar\", \"hidden\": 256, \"conv_channels\": 16, \"stream_hidden\": 128, \"buffer_size\": 300000, \"batch_size\": 128, \"learning_rate\": 0.0005, \"gamma\": 0.995, \"n_step\": 3, \"quantiles\": 0, \"act_quantiles\": 0, \"reward_scale\": 0.1, \"learning_starts\": 5000, \"updates_per_vector_step\": 1, \"target_update_steps\": 4000, \"eps_start\": 1.0, \"eps_end\": 0.02, \"eps_fraction\": 0.17, \"max_grad_norm\": 10.0, \"log_every_updates\": 100, \"checkpoint_steps\": 100000, \"validate_steps\": 150000, \"validation_episodes\": 128, \"validation_people_max\": 1, \"lr_final_fraction\": 0.1, \"ema_decay\": 0.9995, \"replay_failures\": 0.5, \"replay_pool\": 2000, \"replay_max\": 3, \"replay_rewind_max\": 0, \"prioritized\": false, \"per_alpha\": 0.6, \"per_beta_start\": 0.4, \"keep_validated\": true, \"torch_threads\": 1}"
        - file: "runs/paper_conv16_pm1_s8/validated/ema_2100000.pt"
          steps: 2100000
          episodes: 8496
          seed: 8
          wall_time_s: 4417  # training time up to this network
          selected: "validated every 150000 steps on 128 worlds from seed 2^61 (best.pt: the best of them); this network: step 2100000, score 0.898, the weights' moving average (decay 0.9995)"
          world_seeds: "8 * 10^9 + k, k = 0, 1, ..."
          settings: "{\"algo\": \"d3qn\", \"reward\": \"paper\", \"seed\": 8, \"total_steps\": 2100000, \"num_envs\": 16, \"collision_penalty\": -10.0, \"progress_weight\": 2.0, \"arrival_bonus\": 10.0, \"step_cost\": -0.01, \"clearance_safe_m\": 0.3, \"clearance_weight\": 5.0, \"person_clearance_safe_m\": 1.0, \"person_clearance_weight\": 0.0, \"collision_margin_m\": 0.1, \"person_margin_m\": 0.0, \"people_min\": 1, \"people_max\": 2, \"person_speed_max_mps\": 0.6, \"person_route_half_min_m\": 1.0, \"init_from\": \"\", \"sectors\": 72, \"stack\": 5, \"frame_offsets\": \"0,1,2,4,8\", \"motion_compensated\": true, \"clip_range_m\": 3.5, \"sensor\": \"lidar\", \"hidden\": 256, \"conv_channels\": 16, \"stream_hidden\": 128, \"buffer_size\": 300000, \"batch_size\": 128, \"learning_rate\": 0.0005, \"gamma\": 0.995, \"n_step\": 3, \"quantiles\": 0, \"act_quantiles\": 0, \"reward_scale\": 0.1, \"learning_starts\": 5000, \"updates_per_vector_step\": 1, \"target_update_steps\": 4000, \"eps_start\": 1.0, \"eps_end\": 0.02, \"eps_fraction\": 0.17, \"max_grad_norm\": 10.0, \"log_every_updates\": 100, \"checkpoint_steps\": 100000, \"validate_steps\": 150000, \"validation_episodes\": 128, \"validation_people_max\": 1, \"lr_final_fraction\": 0.1, \"ema_decay\": 0.9995, \"replay_failures\": 0.5, \"replay_pool\": 2000, \"replay_max\": 3, \"replay_rewind_max\": 0, \"prioritized\": false, \"per_alpha\": 0.6, \"per_beta_start\": 0.4, \"keep_validated\": true, \"torch_threads\": 1}"
    - file: "runs/shipped_paper.pt"
      steps: 1000000
      imported: "models/d3qn_paper.onnx, fnv1a64 0x374466e9f877be2a, as committed in d31f658 (rebuilt by tools/import_onnx.py; its card says how it was made)"
      selected: "distilled (tools/distill.py) from the mean Q-values of 5 networks: 4 rounds of 250000 states (round 0 driven by the teachers, then by the student), 2 epochs after each; the best round on 256 validation worlds from seed 2^61: round 3, score 0.980"
  torch: "2.15.0+cu132"
export:
  opset: 17
  exporter: "torch.onnx.export, dynamo=False"
  graph: "plain MLP (Gemm, Relu); the dueling aggregation folded into the last layer; a convolutional front (Slice and Concat for the circular padding, Conv of 1 x 5 kernels, Relu, Flatten) before the Gemm layers"
  max_abs_diff_folded_vs_trained: 8.79e-07
evaluation:  # activeslam_policy_eval (C++, OpenCV DNN, ground-truth pose)
  episodes: 200
  seed_base: 4611686018427387904
  success_rate: 0.0
  collision_rate: 0.035
  timeout_rate: 0.965
  survival_rate: 0.965
  mean_steps: 489.3
  mean_min_clearance_m: 0.12599328950047492
  worlds: "{\"people_max\": 1, \"people_min\": 0, \"static_max\": 7, \"static_min\": 2}"
  command: "build/activeslam_policy_eval --model models/d3qn_paper.onnx --episodes 200"
