#pragma once

#include <stdexcept>
#include <string>

namespace activeslam {

/// A configuration or input file that cannot be used. what() reads
/// "<file>[:line]: <field>: <problem>, got <value>", with anything outside printable ASCII
/// written as \xNN (a binary file must not put raw bytes on a terminal).
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& file, const std::string& field, const std::string& problem);
  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }

 private:
  std::string file_, field_;
};

}  // namespace activeslam
