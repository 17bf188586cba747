// robot.yaml, as activeslam_robot reads it at start-up.

#include <cstdint>
#include <string>

#include "fuzz_common.hpp"

#include "activeslam/common/config_error.hpp"
#include "activeslam/node/robot_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)activeslam::node::parse_robot_config(text, "fuzz/robot.yaml", "fuzz");
  } catch (const activeslam::ConfigError& e) {
    activeslam::fuzz::refused(e);
  }
  return 0;
}
