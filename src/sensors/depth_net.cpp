#include "activeslam/sensors/depth_net.hpp"

#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "../common/onnx_model.hpp"
#include "../common/yaml_reader.hpp"
#include "activeslam/common/config_error.hpp"

namespace activeslam::sensors {

namespace fs = std::filesystem;

namespace {

using common::read_bytes;

// [1, C, H, W] as written in the card.
std::vector<int> shape4(common::MapReader& r, const std::string& key, int channels) {
  YAML::Node n = r.get(key);
  const auto v = r.numbers(n, r.field(key), 4);
  std::vector<int> out;
  for (double d : v) {
    if (d != std::floor(d) || d < 1 || d > 4096) r.fail(r.field(key), "expected [1, C, H, W] of positive integers", n);
    out.push_back(static_cast<int>(d));
  }
  if (out[0] != 1 || out[1] != channels)
    r.fail(r.field(key), "expected [1, " + std::to_string(channels) + ", H, W]", n);
  return out;
}

}  // namespace

DepthNetCard load_depth_card(const std::string& card_path) {
  const std::string text = read_bytes(card_path, "depth model card (a YAML file beside the .onnx)");
  const YAML::Node root = common::parse_yaml(text, card_path);
  if (!root || !root.IsMap()) throw ConfigError(card_path, "", "a model card must be a YAML map");
  common::MapReader r(root, "", card_path);
  r.expect_keys({"format", "name", "onnx", "onnx_fnv1a64", "reference", "input", "output", "camera",
                 "training", "export", "evaluation"});
  DepthNetCard c;
  c.card_path = card_path;
  if (r.string("format") != "activeslam-depth-1") r.fail("format", "expected activeslam-depth-1", r.get("format"));
  c.name = r.string("name");
  const fs::path dir = fs::path(card_path).parent_path();
  c.onnx_path = (dir / r.string("onnx")).string();
  c.reference_path = (dir / r.string("reference")).string();
  c.onnx_fnv1a64 = common::hash_field(r, "onnx_fnv1a64");
  common::MapReader in = r.map("input");
  in.expect_keys({"shape", "layout"});
  const auto is = shape4(in, "shape", 3);
  c.input_height_px = is[2];
  c.input_width_px = is[3];
  common::MapReader out = r.map("output");
  out.expect_keys({"shape", "layout"});
  const auto os = shape4(out, "shape", 1);
  c.output_height_px = os[2];
  c.output_width_px = os[3];
  common::MapReader cam = r.map("camera");
  cam.expect_keys({"width_px", "height_px", "fx_px", "mount_height_m", "max_depth_m"});
  if (cam.integer("width_px", -1, 1, 4096) != c.input_width_px)
    cam.fail(cam.field("width_px"), "differs from input.shape's width " + std::to_string(c.input_width_px), cam.get("width_px"));
  if (cam.integer("height_px", -1, 1, 4096) != c.input_height_px)
    cam.fail(cam.field("height_px"), "differs from input.shape's height " + std::to_string(c.input_height_px), cam.get("height_px"));
  c.fx_px = cam.positive("fx_px");
  c.mount_height_m = cam.positive("mount_height_m");
  c.max_depth_m = cam.positive("max_depth_m");
  for (const char* k : {"training", "export", "evaluation"})
    if (r.has(k) && !r.get(k).IsMap()) r.fail(k, "expected a map", r.get(k));
  return c;
}

struct DepthNet::Impl {
  DepthNetCard card;
  cv::dnn::Net net;
  cv::Mat blob;  // [1, 3, H, W]
};

DepthNet::DepthNet(const std::string& model_path) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.card = load_depth_card(common::card_path_for(model_path));
  m.net = common::read_onnx(m.card.onnx_path, m.card.onnx_fnv1a64, m.card.card_path);
  const int sz[4] = {1, 3, m.card.input_height_px, m.card.input_width_px};
  m.blob = cv::Mat(4, sz, CV_32F, cv::Scalar(0.5f));
  cv::Mat o;
  try {
    m.net.setInput(m.blob);
    o = m.net.forward();
  } catch (const cv::Exception& e) {
    throw ConfigError(m.card.onnx_path, "input.shape",
                      "the network rejects an input of the card's shape: " + std::string(e.what()));
  }
  if (o.dims != 4 || o.size[1] != 1 || o.size[2] != m.card.output_height_px || o.size[3] != m.card.output_width_px)
    throw ConfigError(m.card.onnx_path, "output.shape",
                      "the network's output is not the card's [1, 1, " + std::to_string(m.card.output_height_px) +
                          ", " + std::to_string(m.card.output_width_px) + "]");
  for (size_t i = 0; i < o.total(); ++i)
    if (!std::isfinite(o.ptr<float>()[i]))
      throw ConfigError(m.card.onnx_path, "", "the network returns non-finite depth "
                        "(an ONNX opset OpenCV 4.6 runs incorrectly? export with opset 13-17)");
}

DepthNet::~DepthNet() = default;
DepthNet::DepthNet(DepthNet&&) noexcept = default;
DepthNet& DepthNet::operator=(DepthNet&&) noexcept = default;

const DepthNetCard& DepthNet::card() const { return impl_->card; }

void DepthNet::check_camera(const Camera& camera) const {
  const DepthNetCard& c = impl_->card;
  const CameraParams& p = camera.params();
  auto differs = [&](const std::string& field, double card, double cam) {
    throw ConfigError(c.card_path, field, "the network was trained for " + std::to_string(card) +
                                              ", this camera has " + std::to_string(cam));
  };
  if (p.width_px != c.input_width_px) differs("camera.width_px", c.input_width_px, p.width_px);
  if (p.height_px != c.input_height_px) differs("camera.height_px", c.input_height_px, p.height_px);
  if (std::abs(camera.fx_px() - c.fx_px) > 1e-3) differs("camera.fx_px", c.fx_px, camera.fx_px());
  if (std::abs(p.mount_height_m - c.mount_height_m) > 1e-6) differs("camera.mount_height_m", c.mount_height_m, p.mount_height_m);
}

std::vector<float> DepthNet::predict_raw(const std::vector<std::uint8_t>& rgb) {
  Impl& m = *impl_;
  const int H = m.card.input_height_px, W = m.card.input_width_px;
  if (rgb.size() != static_cast<size_t>(H) * W * 3)
    throw std::invalid_argument("DepthNet: an RGB image of " + std::to_string(rgb.size()) + " bytes, the network " +
                                m.card.name + " takes " + std::to_string(W) + "x" + std::to_string(H) + "x3");
  float* b = m.blob.ptr<float>();
  const size_t plane = static_cast<size_t>(H) * W;
  for (size_t i = 0; i < plane; ++i)
    for (size_t ch = 0; ch < 3; ++ch) b[ch * plane + i] = rgb[i * 3 + ch] * (1.0f / 255.0f);
  m.net.setInput(m.blob);
  const cv::Mat o = m.net.forward();
  const float* p = o.ptr<float>();
  return std::vector<float>(p, p + o.total());
}

void DepthNet::predict(const CameraFrame& frame, std::vector<float>& depth_m) {
  const DepthNetCard& c = impl_->card;
  if (frame.width_px != c.input_width_px || frame.height_px != c.input_height_px)
    throw std::invalid_argument("DepthNet: a " + std::to_string(frame.width_px) + "x" + std::to_string(frame.height_px) +
                                " frame, the network " + c.name + " takes " + std::to_string(c.input_width_px) + "x" +
                                std::to_string(c.input_height_px));
  std::vector<float> raw = predict_raw(frame.rgb);
  const cv::Mat small(c.output_height_px, c.output_width_px, CV_32F, raw.data());
  depth_m.resize(static_cast<size_t>(frame.width_px) * frame.height_px);
  cv::Mat full(frame.height_px, frame.width_px, CV_32F, depth_m.data());
  cv::resize(small, full, full.size(), 0, 0, cv::INTER_LINEAR);
  const float lo = 1e-3f, hi = static_cast<float>(c.max_depth_m);
  for (float& d : depth_m) d = std::isfinite(d) ? std::clamp(d, lo, hi) : hi;
}

double check_depth_reference(DepthNet& net) {
  const DepthNetCard& c = net.card();
  const std::string bytes = read_bytes(c.reference_path, "depth reference file");
  const size_t n_in = static_cast<size_t>(c.input_width_px) * c.input_height_px * 3;
  const size_t n_out = static_cast<size_t>(c.output_width_px) * c.output_height_px;
  if (bytes.size() != n_in + n_out * sizeof(float))
    throw ConfigError(c.reference_path, "", "expected " + std::to_string(n_in + n_out * sizeof(float)) +
                                                " bytes (an RGB frame and PyTorch's output), got " +
                                                std::to_string(bytes.size()));
  std::vector<std::uint8_t> rgb(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n_in));
  std::vector<float> want(n_out);
  std::memcpy(want.data(), bytes.data() + n_in, n_out * sizeof(float));
  const std::vector<float> got = net.predict_raw(rgb);
  double worst = 0.0;
  for (size_t i = 0; i < n_out; ++i) {
    if (!std::isfinite(want[i])) throw ConfigError(c.reference_path, "", "non-finite reference output");
    worst = std::max(worst, static_cast<double>(std::abs(got[i] - want[i])));
  }
  return worst;
}

}  // namespace activeslam::sensors
