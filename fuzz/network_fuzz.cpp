// Network loading: QPolicy's constructor on an ONNX file the fuzzer writes, beside a card
// (the tests' wait_stop_goal) whose onnx_fnv1a64 is set to the file's hash, so that every
// input gets past the hash check to OpenCV's importer and the trial forward pass.

#include <cstdint>
#include <cstdio>
#include <string>

#include "activeslam/common/config_error.hpp"
#include "activeslam/common/hash.hpp"
#include "activeslam/policy/q_policy.hpp"
#include "fuzz_common.hpp"

namespace {

std::string card(std::uint64_t hash) {
  return "format: activeslam-policy-1\n"
         "name: fuzz\n"
         "onnx: net.onnx\n"
         "onnx_fnv1a64: \"" + activeslam::hex64(hash) + "\"\n"
         "algo: d3qn\n"
         "reward: goal\n"
         "observation: {size: 10, sectors: 8, clip_range_m: 3.5, stack: 1, with_goal: true,\n"
         "              goal_distance_max_m: 8.0, motion_compensated: false, sensor: lidar}\n"
         "actions:\n"
         "  - [0.4, 0.5235987755982988]\n  - [0.4, 0.2617993877991494]\n  - [0.4, 0.0]\n"
         "  - [0.4, -0.2617993877991494]\n  - [0.4, -0.5235987755982988]\n"
         "  - [0.2, 0.5235987755982988]\n  - [0.2, 0.2617993877991494]\n  - [0.2, 0.0]\n"
         "  - [0.2, -0.2617993877991494]\n  - [0.2, -0.5235987755982988]\n"
         "  - [0.0, 0.0]\n  - [0.0, 0.7853981633974483]\n  - [0.0, -0.7853981633974483]\n"
         "outputs: 13\n";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace activeslam;
  fuzz::write_scratch("net.onnx", data, size);
  const std::string c = card(fnv1a(data, size));
  const std::string card_path =
      fuzz::write_scratch("net.yaml", reinterpret_cast<const std::uint8_t*>(c.data()), c.size());
  try {
    policy::QPolicy p(card_path);
    (void)p.act(std::vector<float>(10, 0.5f));
  } catch (const ConfigError& e) {
    fuzz::refused(e);
  }
  return 0;
}
