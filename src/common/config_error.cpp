#include "activeslam/common/config_error.hpp"

namespace activeslam {

namespace {
std::string printable(const std::string& s) {
  std::string out;
  for (unsigned char c : s) {
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return out;
}
}  // namespace

ConfigError::ConfigError(const std::string& file, const std::string& field,
                         const std::string& problem)
    : std::runtime_error(printable(file + ": " + (field.empty() ? "" : field + ": ") + problem)),
      file_(file),
      field_(field) {}

}  // namespace activeslam
