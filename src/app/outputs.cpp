#include "activeslam/app/outputs.hpp"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <stdexcept>

namespace activeslam::app {

void write_tum(const std::string& path, const std::vector<std::int64_t>& utime,
               const std::vector<Pose2>& poses) {
  std::ofstream out(path);
  out << std::fixed << std::setprecision(6);
  for (size_t i = 0; i < poses.size(); ++i) {
    const auto& p = poses[i];
    out << utime[i] * 1e-6 << ' ' << p.x << ' ' << p.y << " 0 0 0 " << std::sin(p.yaw / 2) << ' '
        << std::cos(p.yaw / 2) << '\n';
  }
  if (!out) throw std::runtime_error("cannot write " + path);
}

}  // namespace activeslam::app
