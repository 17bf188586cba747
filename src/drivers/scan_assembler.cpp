#include "activeslam/drivers/scan_assembler.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace activeslam::drivers {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Of two readings for one beam, which to keep: -inf (something at the sensor) before the
// nearest return, before +inf (none), before NaN (no reading).
int rank(float r) {
  if (std::isnan(r)) return 3;
  if (r == std::numeric_limits<float>::infinity()) return 2;
  if (r == -std::numeric_limits<float>::infinity()) return 0;
  return 1;
}

}  // namespace

ScanAssembler::ScanAssembler(const ScanParams& params) : params_(params) {
  if (params_.beams < 1 || params_.beams > 100000)
    throw std::invalid_argument("beams must be in [1, 100000]");
  if (!(params_.range_min_m >= 0 && params_.range_min_m < params_.range_max_m))
    throw std::invalid_argument("range_min_m must be in [0, range_max_m)");
}

void ScanAssembler::reset() {
  open_ = false;
  last_angle_deg_ = -1.0;
  rejected_in_row_ = 0;
}

void ScanAssembler::begin(std::int64_t utime) {
  cur_ = Revolution{};
  cur_.utime = utime;
  cur_.angle_increment_rad = 2.0 * kPi / params_.beams;
  cur_.angle_min_rad = -kPi;
  cur_.ranges_m.assign(static_cast<std::size_t>(params_.beams), std::numeric_limits<float>::quiet_NaN());
  open_ = true;
}

std::optional<Revolution> ScanAssembler::add(const rplidar::Node& node, std::int64_t utime) {
  ++stats_.nodes;
  const double angle_deg = node.angle_deg();
  bool crossed = false;
  if (last_angle_deg_ >= 0) {
    const double step = std::fmod(angle_deg - last_angle_deg_ + 360.0, 360.0);
    if (step > params_.max_step_deg && ++rejected_in_row_ < 3) {
      ++stats_.implausible;
      return std::nullopt;
    }
    crossed = angle_deg < last_angle_deg_;
  }
  rejected_in_row_ = 0;
  if (node.start && !crossed && last_angle_deg_ >= 0) ++stats_.stray_starts;
  const bool first = last_angle_deg_ < 0 && node.start;
  last_angle_deg_ = angle_deg;
  std::optional<Revolution> done;
  if (crossed || first) {
    if (open_) {
      if (cur_.nodes >= params_.min_nodes) {
        cur_.scan_time_s = (utime - cur_.utime) * 1e-6;
        ++stats_.revolutions;
        done = std::move(cur_);
      } else {
        ++stats_.partial_dropped;
      }
    }
    begin(utime);
  }
  if (!open_) return done;  // waiting for the first start of a revolution

  const double a_dev = angle_deg * kPi / 180.0;
  const double a = params_.clockwise ? -a_dev : a_dev;  // counter-clockwise, REP-103
  const int n = params_.beams;
  long k = std::lround((a - cur_.angle_min_rad) / cur_.angle_increment_rad);
  k %= n;
  if (k < 0) k += n;
  float r;
  const double d = node.distance_m();
  if (node.distance_q2 == 0)
    r = std::numeric_limits<float>::infinity();  // the protocol's "no return"
  else if (d < params_.range_min_m)
    r = -std::numeric_limits<float>::infinity();
  else if (d > params_.range_max_m)
    r = std::numeric_limits<float>::infinity();
  else
    r = static_cast<float>(d);
  float& slot = cur_.ranges_m[static_cast<std::size_t>(k)];
  if (rank(r) < rank(slot) || (rank(r) == 1 && rank(slot) == 1 && r < slot)) slot = r;
  ++cur_.nodes;
  return done;
}

}  // namespace activeslam::drivers
