// Runs a fuzz target outside libFuzzer, on every file of the folders (or the files) it is
// given: the gcc build's ctest replays the seed corpora and the regression inputs with it,
// so an input that once crashed a parser fails the test suite if the crash comes back.

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size);

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  for (int i = 1; i < argc; ++i) {
    // --optional=DIR: a folder that may not exist yet (a target's regressions/ before its
    // first finding).
    const std::string arg = argv[i];
    const bool optional = arg.rfind("--optional=", 0) == 0;
    const fs::path p(optional ? arg.substr(11) : arg);
    if (optional && !fs::exists(p)) continue;
    if (fs::is_directory(p)) {
      for (const auto& e : fs::recursive_directory_iterator(p))
        if (e.is_regular_file()) files.push_back(e.path());
    } else if (fs::is_regular_file(p)) {
      files.push_back(p);
    } else {
      std::fprintf(stderr, "%s: no such file or folder\n", argv[i]);
      return 2;
    }
  }
  // An empty list would pass without testing anything.
  if (files.empty()) {
    std::fprintf(stderr, "usage: %s [--optional=]FILE_OR_FOLDER... (found no input files)\n", argv[0]);
    return 2;
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::fprintf(stderr, "%s\n", f.c_str());  // the last name printed is the one that crashed
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  }
  std::printf("%zu inputs, no crash\n", files.size());
  return 0;
}
