# Model card of fcrn_depth: what the depth network expects and how it was made.
# Read by the C++ loader (src/sensors/depth_net.cpp), which checks it against the network.
format: activeslam-depth-1
name: fcrn_depth
onnx: fcrn_depth.onnx
onnx_fnv1a64: "0x622f498fe8b2246c"
reference: fcrn_depth.reference.bin
input:
  shape: [1, 3, 128, 160]
  layout: "NCHW, R G B, value / 255 (0..1), row 0 at the top"
output:
  shape: [1, 1, 32, 40]
  layout: "z-depth in m at a quarter of the resolution; the runtime resizes it bilinearly to the input size"
camera:
  width_px: 160
  height_px: 128
  fx_px: 147.3416708188623
  mount_height_m: 0.35
  max_depth_m: 10.0
training:
  frames: 12000
  epochs: 5
  batches: 1875
  seed: 1
  wall_time_s: 537
  loss: "berHu, c = 0.2 max |error| of the batch"
  settings: "{\"seed\": 1, \"train_frames\": 12000, \"test_frames\": 1000, \"every\": 4, \"epochs\": 5, \"batch_size\": 32, \"learning_rate\": 0.002, \"weight_decay\": 0.0001, \"width\": 16, \"torch_threads\": 1, \"out\": \"runs/fcrn_s1\", \"export\": \"\", \"models_dir\": \"models\", \"built_by\": \"\", \"progress\": false}"
  torch: "2.15.0+cu132"
  built_by: "bash tools/make_models.sh fcrn"
  commit: "2b22784"
export:
  opset: 13
  exporter: "torch.onnx.export, dynamo=False"
evaluation:  # held-out rendered worlds, full resolution, every pixel
  frames: 1000
  world_seed_base: 4611686018427387904
  rel: 0.0646
  rms_m: 0.1783
  log10: 0.0246
  delta_1_25: 0.9439
  delta_1_25_2: 0.9790
  delta_1_25_3: 0.9902
  nyu_fcrn: "rel 0.127, rms 0.573 m, delta1 0.811 (Laina et al. 2016 on NYU Depth v2)"
