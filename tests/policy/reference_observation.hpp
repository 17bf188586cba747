#pragma once
// The motion-compensated observation as ObservationBuilder computed it before its pooling was
// made cheaper (std::atan2, std::hypot and Pose2::transform for every point): the test checks
// that the builder still gives exactly these floats, and activeslam_bench times it as the
// baseline. Test support only.

#include <algorithm>
#include <cmath>
#include <deque>
#include <vector>

#include "activeslam/policy/observation.hpp"

namespace activeslam::policy::reference {

class MotionCompensatedObservation {
 public:
  explicit MotionCompensatedObservation(const ObservationParams& p) : p_(p) {
    if (p.frame_offsets.empty())
      for (int k = 0; k < p.stack; ++k) offsets_.push_back(k);
    else
      offsets_ = p.frame_offsets;
  }

  std::vector<float> push(const sensors::LaserScan& scan, const Pose2& X_RL, const Pose2& X_WR,
                          const Vec2& goal_W, const Pose2* X_FR = nullptr) {
    const Pose2& X_F = X_FR ? *X_FR : X_WR;
    std::vector<Vec2> pts;
    const Pose2 X_FL = X_F * X_RL;
    for (size_t i = 0; i < scan.ranges_m.size(); ++i) {
      double r = scan.ranges_m[i];
      if (std::isnan(r) || r >= p_.clip_range_m) continue;
      if (r < 0) r = 1e-3;
      const double a = scan.angle_min_rad + i * scan.angle_increment_rad;
      pts.push_back(X_FL.transform(Vec2{r * std::cos(a), r * std::sin(a)}));
    }
    const size_t depth = static_cast<size_t>(offsets_.back() + 1);
    if (frames_.empty()) {
      frames_.assign(depth, pts);
    } else {
      frames_.push_front(std::move(pts));
      frames_.pop_back();
    }
    std::vector<float> obs;
    for (int k : offsets_) {
      const std::vector<float> fr = pool(frames_[static_cast<size_t>(k)], X_F);
      obs.insert(obs.end(), fr.begin(), fr.end());
    }
    if (p_.with_goal) {
      const Vec2 g = X_WR.inverse().transform(goal_W);
      obs.push_back(static_cast<float>(std::min(1.0, std::hypot(g.x, g.y) / p_.goal_distance_max_m)));
      obs.push_back(static_cast<float>(std::atan2(g.y, g.x) / kPi));
    }
    return obs;
  }

 private:
  std::vector<float> pool(const std::vector<Vec2>& points_F, const Pose2& X_FR) const {
    std::vector<float> out(static_cast<size_t>(p_.sectors), 1.0f);
    const Pose2 X_RF = X_FR.inverse();
    const double width = 2 * kPi / p_.sectors;
    for (const Vec2& q_F : points_F) {
      const Vec2 q = X_RF.transform(q_F);
      const double r = std::hypot(q.x, q.y);
      if (r >= p_.clip_range_m) continue;
      const int k = std::clamp(static_cast<int>((std::atan2(q.y, q.x) + kPi) / width), 0, p_.sectors - 1);
      out[static_cast<size_t>(k)] = std::min(out[static_cast<size_t>(k)], static_cast<float>(r / p_.clip_range_m));
    }
    return out;
  }

  ObservationParams p_;
  std::vector<int> offsets_;
  std::deque<std::vector<Vec2>> frames_;
};

}  // namespace activeslam::policy::reference
