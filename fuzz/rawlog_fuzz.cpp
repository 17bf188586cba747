// MRPT rawlogs (plain or gzip), through read_rawlog, which takes a path.

#include <cstdint>

#include "activeslam/common/config_error.hpp"
#include "activeslam/slam/rawlog.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const std::string path = activeslam::fuzz::write_scratch("input.rawlog", data, size);
  try {
    (void)activeslam::slam::read_rawlog(path);
  } catch (const activeslam::ConfigError& e) {
    activeslam::fuzz::refused(e);
  }
  return 0;
}
