#pragma once
// The FCRN depth network (tools/train_fcrn.py, ONNX run through OpenCV's DNN module) and its
// card: depth predicted from one RGB frame, for camera mode's obstacles. The card
// (models/fcrn_depth.yaml beside models/fcrn_depth.onnx) names the input and output shapes
// and the camera the network was trained for; loading checks them against the network and
// against the camera it will see, so a stale or swapped model fails at start-up.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "activeslam/sensors/camera.hpp"

namespace activeslam::sensors {

struct DepthNetCard {
  std::string name;
  std::string onnx_path;           ///< resolved against the card's folder
  std::uint64_t onnx_fnv1a64 = 0;
  std::string reference_path;      ///< parity reference: one frame and PyTorch's output
  int input_width_px = 0, input_height_px = 0;
  int output_width_px = 0, output_height_px = 0;
  double fx_px = 0.0;              ///< the camera it was trained on
  double mount_height_m = 0.0;
  double max_depth_m = 0.0;
  std::string card_path;
};

/// Reads a card strictly (unknown keys rejected by name). Throws ConfigError naming the file,
/// field and value.
DepthNetCard load_depth_card(const std::string& card_path);

class DepthNet {
 public:
  /// "models/fcrn_depth.onnx", its .yaml, or a bare name looked up in models/. Throws
  /// ConfigError on a missing, corrupt or mismatched model (hash, shapes).
  explicit DepthNet(const std::string& model_path);
  ~DepthNet();
  DepthNet(DepthNet&&) noexcept;
  DepthNet& operator=(DepthNet&&) noexcept;

  const DepthNetCard& card() const;

  /// Throws ConfigError when the camera differs from the one the network was trained on.
  void check_camera(const Camera& camera) const;

  /// The network's own output (output_height_px x output_width_px, row-major, m) for an RGB
  /// image of the input size. Throws std::invalid_argument on a wrong size.
  std::vector<float> predict_raw(const std::vector<std::uint8_t>& rgb);

  /// Depth at the frame's resolution (bilinear from the network's output), clipped to
  /// (0, max_depth_m]. Throws std::invalid_argument when the frame is not the input size.
  void predict(const CameraFrame& frame, std::vector<float>& depth_m);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The largest difference between the network's output through OpenCV and PyTorch's on the
/// reference frame. Throws ConfigError on a missing or malformed reference file.
double check_depth_reference(DepthNet& net);

}  // namespace activeslam::sensors
