#pragma once
// For the tests of the two network loaders (QPolicy, DepthNet): copies of a shipped model,
// broken one way at a time, and the error each load gives.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "activeslam/common/config_error.hpp"

namespace activeslam::testing {

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline void spit(const std::filesystem::path& p, const std::string& s) {
  std::ofstream(p, std::ios::binary) << s;
}

/// `s` with the first `from` replaced; a test fails when there is none (a stale fixture).
inline std::string replace_once(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

/// Writes `card` to card_path and loads model_path as a Model: the ConfigError's message, or
/// "" when it loaded.
template <class Model>
std::string load_error(const std::filesystem::path& card_path, const std::string& card,
                       const std::filesystem::path& model_path) {
  spit(card_path, card);
  try {
    Model m(model_path.string());
    return "";
  } catch (const ConfigError& e) {
    return e.what();
  }
}

}  // namespace activeslam::testing
