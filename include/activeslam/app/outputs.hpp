#pragma once
// Files a run leaves behind.

#include <cstdint>
#include <string>
#include <vector>

#include "activeslam/common/pose2.hpp"

namespace activeslam::app {

/// TUM trajectory format (timestamp_s x y z qx qy qz qw), as read by evo.
/// Throws std::runtime_error naming the file when it cannot be written.
void write_tum(const std::string& path, const std::vector<std::int64_t>& utime,
               const std::vector<Pose2>& poses);

}  // namespace activeslam::app
