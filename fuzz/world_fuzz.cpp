// World files: what activeslam_run --world does with a file (load_world_file: parse, then
// the checks across fields), and the writer's promise that what it writes reads back.

#include <cstdint>
#include <cstdlib>
#include <string>

#include "fuzz_common.hpp"

#include "activeslam/sim/world_io.hpp"
#include "activeslam/sim/world_validate.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace activeslam;
  const std::string text(reinterpret_cast<const char*>(data), size);
  sim::WorldSpec w;
  try {
    w = sim::parse_world_yaml(text, "fuzz.yaml");
    sim::validate_world(w);
  } catch (const ConfigError& e) {
    fuzz::refused(e);
    return 0;
  }
  // A valid world, written and read back, must still be valid.
  const sim::WorldSpec back = sim::parse_world_yaml(sim::world_to_yaml(w), "fuzz.yaml (written)");
  sim::validate_world(back);
  return 0;
}
