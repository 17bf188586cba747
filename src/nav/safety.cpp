#include "activeslam/nav/safety.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace activeslam::nav {

SafetyFilter::SafetyFilter(const SafetyParams& p) : p_(p) {
  if (!(p.max_v_mps > 0 && p.max_omega_radps > 0 && p.max_accel_mps2 > 0 && p.max_alpha_radps2 > 0 &&
        p.robot_radius_m > 0 && p.stop_distance_m >= 0))
    throw std::invalid_argument("SafetyParams: limits and robot_radius_m must be > 0, "
                                "stop_distance_m >= 0");
}

double SafetyFilter::free_run_m(const std::vector<Vec2>& points_R, int sign) const {
  double run = std::numeric_limits<double>::infinity();
  // The footprint swept straight ahead is a corridor of the robot's width; a point in it is
  // met when the front of the disc (grown by the stop distance) reaches it.
  for (const Vec2& q : points_R) {
    const double along = sign * q.x;
    if (!std::isfinite(along) || !std::isfinite(q.y)) continue;
    const double lateral = std::abs(q.y);
    const double reach = p_.robot_radius_m + p_.stop_distance_m;
    if (lateral >= reach) continue;
    const double edge = std::sqrt(reach * reach - lateral * lateral);
    if (along <= 0) continue;  // driving away from it, however close
    run = std::min(run, std::max(0.0, along - edge));
  }
  return run;
}

namespace {
std::string stop_reason(double stop_distance_m, double v_mps) {
  return "obstacle within " + std::to_string(stop_distance_m) + " m " + (v_mps > 0 ? "ahead" : "behind");
}
}  // namespace

std::optional<SafetyResult> SafetyFilter::stop_now(const std::vector<Vec2>& points_R) {
  if (last_.v_mps == 0.0 || free_run_m(points_R, last_.v_mps > 0 ? 1 : -1) > 0.0) return std::nullopt;
  SafetyResult out;
  out.stopped = true;
  out.reason = stop_reason(p_.stop_distance_m, last_.v_mps);
  out.twist = {0.0, last_.omega_radps};  // turning on the spot stays allowed
  last_ = out.twist;
  return out;
}

SafetyResult SafetyFilter::filter(const Twist& wish, const std::vector<Vec2>& points_R, double dt_s) {
  SafetyResult out;
  if (!std::isfinite(wish.v_mps) || !std::isfinite(wish.omega_radps)) {
    out.reason = "non-finite command (" + std::to_string(wish.v_mps) + " m/s, " +
                 std::to_string(wish.omega_radps) + " rad/s) refused";
    last_ = {};
    out.stopped = true;
    return out;
  }
  const double dt = std::isfinite(dt_s) && dt_s > 0 ? dt_s : 0.0;
  Twist t{std::clamp(wish.v_mps, -p_.max_v_mps, p_.max_v_mps),
          std::clamp(wish.omega_radps, -p_.max_omega_radps, p_.max_omega_radps)};
  if (t.v_mps != wish.v_mps || t.omega_radps != wish.omega_radps) out.reason = "velocity limit";
  auto toward = [](double from, double to, double step) {
    return std::clamp(to, from - step, from + step);
  };
  const double v = toward(last_.v_mps, t.v_mps, p_.max_accel_mps2 * dt);
  const double w = toward(last_.omega_radps, t.omega_radps, p_.max_alpha_radps2 * dt);
  if (v != t.v_mps || w != t.omega_radps) out.reason = "acceleration limit";
  t = {v, w};
  // Turning on the spot is always allowed: a round robot sweeps nothing new.
  if (t.v_mps != 0.0) {
    const double run = free_run_m(points_R, t.v_mps > 0 ? 1 : -1);
    if (run <= 0.0) {
      t.v_mps = 0.0;
      out.stopped = true;
      out.reason = stop_reason(p_.stop_distance_m, wish.v_mps);
    } else if (dt > 0 && std::abs(t.v_mps) * dt > run) {
      // Not past the stop distance before the next command can stop it.
      t.v_mps = std::copysign(run / dt, t.v_mps);
      out.reason = "slowing for an obstacle";
    }
  }
  out.twist = t;
  last_ = t;
  return out;
}

}  // namespace activeslam::nav
