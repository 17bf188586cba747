#pragma once
// Shared by the fuzz targets: a scratch folder for the parsers that read a path.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "activeslam/common/config_error.hpp"

namespace activeslam::fuzz {

// The refusal is the expected outcome; ACTIVESLAM_FUZZ_VERBOSE=1 prints it, to check that a
// regression input gets a message naming file, field and value.
inline void refused(const ConfigError& e) {
  static const bool verbose = std::getenv("ACTIVESLAM_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "  refused: %s\n", e.what());
}

// One folder per process: libFuzzer's -fork/-jobs workers must not overwrite each
// other's input.
inline const std::string& scratch_dir() {
  static const std::string dir = [] {
    namespace fs = std::filesystem;
    const char* t = std::getenv("TMPDIR");
    fs::path p = fs::path(t && *t ? t : "/tmp") / ("activeslam_fuzz." + std::to_string(getpid()));
    fs::create_directories(p);
    return p.string();
  }();
  // Registered once `dir` is complete, so that it runs before `dir` is destroyed. A process
  // that crashes leaves its folder behind, with the input that did it.
  static const bool cleanup = (std::atexit([] {
                                 std::error_code ignored;
                                 std::filesystem::remove_all(dir, ignored);
                               }),
                               true);
  (void)cleanup;
  return dir;
}

inline std::string write_scratch(const std::string& name, const std::uint8_t* data, size_t size) {
  const std::string path = scratch_dir() + "/" + name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) {
    std::perror(path.c_str());
    std::abort();  // the harness, not the parser, failed: no result would mean anything
  }
  return path;
}

}  // namespace activeslam::fuzz
