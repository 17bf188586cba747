// Model cards (the YAML beside a network): what QPolicy reads before it opens the network.

#include <cstdint>
#include <string>

#include "fuzz_common.hpp"

#include "activeslam/common/config_error.hpp"
#include "activeslam/policy/q_policy.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const activeslam::policy::ModelCard c = activeslam::policy::parse_model_card(text, "fuzz/card.yaml");
    // A card that is accepted must describe a table QPolicy can index.
    if (c.actions.empty()) __builtin_trap();
    (void)c.action(static_cast<int>(c.actions.size()) - 1);
  } catch (const activeslam::ConfigError& e) {
    activeslam::fuzz::refused(e);
  }
  return 0;
}
