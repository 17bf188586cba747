#include "activeslam/drivers/kobuki_base.hpp"

#include <algorithm>
#include <cmath>

namespace activeslam::drivers {
namespace {

constexpr double kPi = 3.14159265358979323846;

double wrap(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0) a += 2.0 * kPi;
  return a - kPi;
}

std::string sides(std::uint8_t bits, const char* right, const char* middle, const char* left) {
  std::string s;
  auto add = [&](const char* n) { s += (s.empty() ? "" : " ") + std::string(n); };
  if (bits & 0x04 && left) add(left);
  if (bits & 0x02 && middle) add(middle);
  if (bits & 0x01 && right) add(right);
  return s;
}

// A flag byte's change as an event.
void watch(Hazard h, std::uint8_t now, std::uint8_t& was, const std::string& detail,
           std::vector<HazardEvent>& events) {
  if (now == was) return;
  HazardEvent e;
  e.hazard = h;
  e.active = now != 0;
  e.detail = std::string(to_string(h)) + " " + (now ? detail : "cleared");
  events.push_back(e);
  was = now;
}

}  // namespace

const char* to_string(Hazard h) {
  switch (h) {
    case Hazard::kBumper: return "bumper";
    case Hazard::kCliff: return "cliff";
    case Hazard::kWheelDrop: return "wheel_drop";
  }
  return "?";
}

KobukiBase::KobukiBase(const KobukiParams& params) : params_(params) {}

void KobukiBase::restart_stream() {
  last_basic_.reset();
  last_gyro_.reset();
}

void KobukiBase::on_feedback(const kobuki::Feedback& fb, std::int64_t utime,
                             std::vector<HazardEvent>& events) {
  ++stats_.packets;
  if (!fb.basic) return;
  const kobuki::BasicSensorData& b = *fb.basic;

  const std::uint8_t bumper_was = bumper_, cliff_was = cliff_, drop_was = wheel_drop_;
  watch(Hazard::kBumper, b.bumper, bumper_, sides(b.bumper, "right", "central", "left"), events);
  watch(Hazard::kCliff, b.cliff, cliff_, sides(b.cliff, "right", "central", "left"), events);
  watch(Hazard::kWheelDrop, b.wheel_drop, wheel_drop_, sides(b.wheel_drop, "right", "left", nullptr), events);
  if ((b.bumper && !bumper_was) || (b.cliff && !cliff_was) || (b.wheel_drop && !drop_was)) {
    ++stats_.hazard_stops;
    cmd_us_.reset();  // the command that drove into it does not resume by itself
    v_cmd_ = omega_cmd_ = 0.0;
  }

  double dt_s = 0.0;
  if (last_basic_) {
    const int dl_ticks = kobuki::tick_delta(b.left_encoder, last_basic_->left_encoder);
    const int dr_ticks = kobuki::tick_delta(b.right_encoder, last_basic_->right_encoder);
    const double dl = dl_ticks * params_.tick_to_m, dr = dr_ticks * params_.tick_to_m;
    const double ds = 0.5 * (dl + dr);
    double dyaw = (dr - dl) / params_.wheel_base_m;
    if (params_.yaw_source == YawSource::kGyro && fb.inertial && last_gyro_) {
      // The angle runs over -180..180 deg and wraps there, not at the int16 range.
      int d = fb.inertial->angle_centideg - *last_gyro_;
      if (d > 18000) d -= 36000;
      if (d < -18000) d += 36000;
      dyaw = d * 0.01 * kPi / 180.0;
    }
    const double mid = pose_.yaw_rad + 0.5 * dyaw;
    pose_.x_m += ds * std::cos(mid);
    pose_.y_m += ds * std::sin(mid);
    pose_.yaw_rad = wrap(pose_.yaw_rad + dyaw);
    // The base's own clock gives the interval; the host's when it is implausible.
    const int dt_ms = static_cast<std::uint16_t>(b.timestamp_ms - last_basic_->timestamp_ms);
    dt_s = dt_ms > 0 && dt_ms < 1000 ? dt_ms * 1e-3 : (utime - pose_.utime) * 1e-6;
    if (dt_s > 0) {
      pose_.v_mps = ds / dt_s;
      pose_.omega_radps = dyaw / dt_s;
    }
  }
  last_basic_ = b;
  if (fb.inertial) last_gyro_ = fb.inertial->angle_centideg;
  if (!history_.empty() && utime <= history_.back().utime) {
    if (history_.back().utime - utime > 1'000'000) history_.clear();  // the clock was set back
    else utime = history_.back().utime + 1;  // packets read in one go: keep the times apart
  }
  pose_.utime = utime;
  history_.push_back(pose_);
  const auto keep_us = static_cast<std::int64_t>(params_.history_s * 1e6);
  while (history_.size() > 2 && history_.front().utime < utime - keep_us) history_.pop_front();
}

void KobukiBase::set_command(double v_mps, double omega_radps, std::int64_t now_us) {
  v_cmd_ = std::clamp(v_mps, -params_.max_v_mps, params_.max_v_mps);
  omega_cmd_ = std::clamp(omega_radps, -params_.max_omega_radps, params_.max_omega_radps);
  cmd_us_ = now_us;
}

kobuki::BaseControl KobukiBase::command(std::int64_t now_us, StopReason* why) {
  StopReason r = StopReason::kNone;
  double v = v_cmd_, w = omega_cmd_;
  if (!cmd_us_) {
    r = StopReason::kNoCommand;
  } else if (now_us - *cmd_us_ > static_cast<std::int64_t>(params_.cmd_timeout_s * 1e6)) {
    r = StopReason::kStaleCommand;
    if (!stale_) ++stats_.stale_command_stops;
    stale_ = true;
  } else {
    stale_ = false;
  }
  // Cliff or wheel drop: nothing moves. Bumper (at the front): backing off is allowed.
  if (cliff_ || wheel_drop_ || (bumper_ && v > 0.0)) r = StopReason::kHazard;
  if (r != StopReason::kNone) v = w = 0.0;
  if (why) *why = r;
  return kobuki::to_base_control(v, w, params_.wheel_base_m);
}

std::optional<OdomSample> KobukiBase::latest() const {
  if (history_.empty()) return std::nullopt;
  return history_.back();
}

std::optional<OdomSample> KobukiBase::odometry_at(std::int64_t utime) {
  if (history_.empty() || utime < history_.front().utime) {
    ++stats_.unpaired;
    return std::nullopt;
  }
  const OdomSample& last = history_.back();
  OdomSample s;
  if (utime >= last.utime) {
    const double dt = (utime - last.utime) * 1e-6;
    if (dt > params_.max_extrapolation_s) {
      ++stats_.unpaired;
      return std::nullopt;
    }
    s = last;
    const double mid = last.yaw_rad + 0.5 * last.omega_radps * dt;
    s.x_m += last.v_mps * dt * std::cos(mid);
    s.y_m += last.v_mps * dt * std::sin(mid);
    s.yaw_rad = wrap(last.yaw_rad + last.omega_radps * dt);
  } else {
    auto hi = std::upper_bound(history_.begin(), history_.end(), utime,
                               [](std::int64_t t, const OdomSample& o) { return t < o.utime; });
    const OdomSample& b = *hi;
    const OdomSample& a = *(hi - 1);
    const double f = static_cast<double>(utime - a.utime) / static_cast<double>(b.utime - a.utime);
    s.x_m = a.x_m + f * (b.x_m - a.x_m);
    s.y_m = a.y_m + f * (b.y_m - a.y_m);
    s.yaw_rad = wrap(a.yaw_rad + f * wrap(b.yaw_rad - a.yaw_rad));
    s.v_mps = a.v_mps + f * (b.v_mps - a.v_mps);
    s.omega_radps = a.omega_radps + f * (b.omega_radps - a.omega_radps);
  }
  s.utime = utime;
  ++stats_.paired;
  return s;
}

}  // namespace activeslam::drivers
