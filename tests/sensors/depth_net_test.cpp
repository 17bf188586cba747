// The shipped depth network through OpenCV DNN: PyTorch's output on the reference frame,
// depth that tracks the truth on a rendered frame, and clear errors for bad models.
#include "activeslam/sensors/depth_net.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "activeslam/training/camera_frames.hpp"
#include "activeslam/common/config_error.hpp"
#include "activeslam/common/hash.hpp"
#include "../common/model_files.hpp"

namespace activeslam::sensors {
namespace {

namespace fs = std::filesystem;
const fs::path kModels = ACTIVESLAM_MODELS_DIR;

using activeslam::testing::slurp;
using activeslam::testing::spit;

TEST(DepthNet, OpenCvReproducesPyTorchOnTheReferenceFrame) {
  DepthNet net("fcrn_depth");
  EXPECT_EQ(net.card().input_width_px, 160);
  EXPECT_EQ(net.card().input_height_px, 128);
  const double d = check_depth_reference(net);
  std::cout << "fcrn_depth: max |OpenCV - PyTorch| " << d << " m\n";
  EXPECT_LE(d, 1e-4);
  net.check_camera(Camera{CameraParams{}});
}

// On held-out frames the prediction is far closer to the truth than a constant guess is;
// a network that ignored its input could not be.
TEST(DepthNet, PredictsDepthThatTracksTheTruth) {
  DepthNet net("fcrn_depth");
  training::DriveFramesParams dp;
  dp.frames = 8;
  dp.seed = (1ULL << 62) + 777;
  double err = 0, spread = 0, mean = 0;
  std::size_t n = 0;
  std::vector<CameraFrame> frames;
  training::drive_frames(dp, CameraParams{}, [&](const CameraFrame& f) { frames.push_back(f); });
  for (const auto& f : frames)
    for (float z : f.depth_m) mean += z, ++n;
  mean /= static_cast<double>(n);
  std::vector<float> pred;
  for (const auto& f : frames) {
    net.predict(f, pred);
    ASSERT_EQ(pred.size(), f.depth_m.size());
    for (size_t i = 0; i < pred.size(); ++i) {
      ASSERT_TRUE(std::isfinite(pred[i]));
      err += std::abs(pred[i] - f.depth_m[i]);
      spread += std::abs(mean - f.depth_m[i]);
    }
  }
  EXPECT_LT(err, 0.5 * spread) << "mean |error| " << err / n << " m against " << spread / n << " m for the mean";
  CameraFrame wrong = frames[0];
  wrong.width_px = 80;
  EXPECT_THROW(net.predict(wrong, pred), std::invalid_argument);
}

class BadDepthModel : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("activeslam_bad_depth_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
    onnx_ = slurp(kModels / "fcrn_depth.onnx");
    card_ = slurp(kModels / "fcrn_depth.yaml");
    spit(dir_ / "m.onnx", onnx_);
    spit(dir_ / "fcrn_depth.reference.bin", slurp(kModels / "fcrn_depth.reference.bin"));
    card_ = replace(card_, "onnx: fcrn_depth.onnx", "onnx: m.onnx");
  }
  void TearDown() override { fs::remove_all(dir_); }
  static std::string replace(const std::string& s, const std::string& from, const std::string& to) {
    return activeslam::testing::replace_once(s, from, to);
  }
  std::string load(const std::string& card) {
    return activeslam::testing::load_error<DepthNet>(dir_ / "m.yaml", card, dir_ / "m.onnx");
  }
  fs::path dir_;
  std::string onnx_, card_;
};

TEST_F(BadDepthModel, TheUnbrokenCopyLoads) { EXPECT_EQ(load(card_), ""); }

TEST_F(BadDepthModel, MissingHashMismatchAndCorrupt) {
  fs::remove(dir_ / "m.onnx");
  std::string m = load(card_);
  EXPECT_NE(m.find("cannot open"), std::string::npos) << m;
  std::string other = onnx_;
  other[other.size() / 2] ^= 0x01;
  spit(dir_ / "m.onnx", other);
  m = load(card_);
  EXPECT_NE(m.find("onnx_fnv1a64"), std::string::npos) << m;
  const std::string garbage = "not an ONNX protobuf \x01\x02";
  spit(dir_ / "m.onnx", garbage);
  const auto at = card_.find("onnx_fnv1a64: \"");
  m = load(card_.substr(0, at) + "onnx_fnv1a64: \"" + hex64(fnv1a(garbage.data(), garbage.size())) + "\"" +
           card_.substr(card_.find('\n', at)));
  EXPECT_NE(m.find("not a well-formed ONNX file"), std::string::npos) << m;
}

TEST_F(BadDepthModel, ShapesThatDisagreeWithTheNetworkOrTheCamera) {
  // An output shape the network does not give.
  std::string m = load(replace(card_, "  shape: [1, 1, 32, 40]", "  shape: [1, 1, 64, 80]"));
  EXPECT_NE(m.find("output.shape"), std::string::npos) << m;
  // An input the card contradicts.
  m = load(replace(card_, "  width_px: 160", "  width_px: 320"));
  EXPECT_NE(m.find("camera.width_px"), std::string::npos) << m;
  m = load(replace(card_, "  shape: [1, 3, 128, 160]", "  shape: [1, 1, 128, 160]"));
  EXPECT_NE(m.find("input.shape"), std::string::npos) << m;
  m = load(card_ + "colour_space: hsv\n");
  EXPECT_NE(m.find("unknown key 'colour_space'"), std::string::npos) << m;
  m = load(replace(card_, "format: activeslam-depth-1", "format: activeslam-policy-1"));
  EXPECT_NE(m.find("format"), std::string::npos) << m;
  // A camera it was not trained for.
  spit(dir_ / "m.yaml", card_);
  DepthNet net((dir_ / "m.onnx").string());
  CameraParams wide;
  wide.hfov_rad = 1.2;
  try {
    net.check_camera(Camera{wide});
    FAIL() << "a wider camera passed";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("camera.fx_px"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace activeslam::sensors
