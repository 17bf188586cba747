#pragma once
// Private to the library: what loading a network and its card takes, the same for the
// policy (policy::QPolicy) and the depth network (sensors::DepthNet). Header-only, like
// yaml_reader.hpp, and kept out of include/ so that no OpenCV type reaches a public header.

#include <opencv2/dnn.hpp>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "activeslam/common/config_error.hpp"
#include "activeslam/common/hash.hpp"
#include "onnx_check.hpp"
#include "yaml_reader.hpp"

namespace activeslam::common {

inline std::string read_bytes(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, "", "cannot open the " + what);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// "models/NAME.onnx", "models/NAME.yaml" or "models/NAME" -> the card's path; a bare name
/// is looked up in the source tree's models/ folder.
inline std::string card_path_for(const std::string& model_path) {
  namespace fs = std::filesystem;
  fs::path p(model_path);
  if (!fs::exists(p) && p.parent_path().empty() && !p.has_extension()) {
#ifdef ACTIVESLAM_MODELS_DIR
    p = fs::path(ACTIVESLAM_MODELS_DIR) / p;
#endif
  }
  if (p.extension() == ".yaml") return p.string();
  if (p.extension() == ".onnx") return p.replace_extension(".yaml").string();
  return p.string() + ".yaml";
}

/// The card's `key`: "0x" and 16 hex digits.
inline std::uint64_t hash_field(MapReader& r, const std::string& key) {
  const std::string h = r.string(key);
  try {
    size_t used = 0;
    if (h.rfind("0x", 0) != 0) throw std::invalid_argument("no 0x");
    const std::uint64_t v = std::stoull(h.substr(2), &used, 16);
    if (used != h.size() - 2) throw std::invalid_argument("trailing");
    return v;
  } catch (const std::exception&) {
    r.fail(r.field(key), "expected a 64-bit hex number like 0x0123456789abcdef", r.get(key));
  }
  return 0;
}

/// The network at onnx_path, refused unless its bytes hash to the card's onnx_fnv1a64, its
/// tensors hold what their dims say (check_onnx_tensors) and OpenCV reads it; set up for
/// OpenCV's own CPU backend.
inline cv::dnn::Net read_onnx(const std::string& onnx_path, std::uint64_t expected_fnv1a64,
                              const std::string& card_path) {
  const std::string bytes = read_bytes(onnx_path, "ONNX network named by the card");
  const std::uint64_t h = fnv1a(bytes.data(), bytes.size());
  if (h != expected_fnv1a64)
    throw ConfigError(onnx_path, "onnx_fnv1a64",
                      "the network's hash " + hex64(h) + " differs from its card's " +
                          hex64(expected_fnv1a64) + " (" + card_path +
                          "): a network and card from different exports");
  check_onnx_tensors(bytes, onnx_path);  // what OpenCV's importer would trust
  cv::dnn::Net net;
  try {
    net = cv::dnn::readNetFromONNX(bytes.data(), bytes.size());
  } catch (const cv::Exception& e) {
    throw ConfigError(onnx_path, "", std::string("OpenCV cannot read the network: ") + e.what());
  }
  if (net.empty()) throw ConfigError(onnx_path, "", "OpenCV read an empty network");
  net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  return net;
}

}  // namespace activeslam::common
