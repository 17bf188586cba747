#include "activeslam/policy/observation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace activeslam::policy {

namespace {

// The newest frame in front; the first frame fills the whole stack (no history yet).
template <typename Frame>
void push_frame(std::deque<Frame>& stack, Frame frame, int depth) {
  if (stack.empty()) {
    stack.assign(static_cast<size_t>(depth), std::move(frame));
    return;
  }
  stack.push_front(std::move(frame));
  stack.pop_back();
}

}  // namespace

ObservationBuilder::ObservationBuilder(const ObservationParams& p) : p_(p) {
  if (p.sectors < 1 || p.stack < 1 || !(p.clip_range_m > 0) || !(p.goal_distance_max_m > 0))
    throw std::invalid_argument("ObservationParams: sectors and stack must be >= 1, clip_range_m and "
                                "goal_distance_max_m > 0, got sectors " + std::to_string(p.sectors) +
                                ", stack " + std::to_string(p.stack) + ", clip_range_m " +
                                std::to_string(p.clip_range_m) + ", goal_distance_max_m " +
                                std::to_string(p.goal_distance_max_m));
  if (p.frame_offsets.empty()) {
    for (int k = 0; k < p.stack; ++k) offsets_.push_back(k);
  } else {
    offsets_ = p.frame_offsets;
    bool ok = static_cast<int>(offsets_.size()) == p.stack && offsets_[0] == 0;
    for (size_t k = 1; ok && k < offsets_.size(); ++k) ok = offsets_[k] > offsets_[k - 1];
    if (!ok || offsets_.back() > 1000) {
      std::string got;
      for (int v : offsets_) got += (got.empty() ? "" : ", ") + std::to_string(v);
      throw std::invalid_argument("ObservationParams: frame_offsets must be stack (" +
                                  std::to_string(p.stack) + ") increasing steps from 0 up to 1000, got [" +
                                  got + "]");
    }
  }
}

int ObservationBuilder::size() const { return p_.sectors * p_.stack + (p_.with_goal ? 2 : 0); }

void ObservationBuilder::reset() {
  frames_.clear();
  points_F_.clear();
}

std::vector<float> ObservationBuilder::pool(const std::vector<Vec2>& points_F,
                                            const Pose2& X_FR) const {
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

std::vector<float> ObservationBuilder::sectors(const sensors::LaserScan& scan,
                                               const Pose2& X_RL) const {
  std::vector<float> out(static_cast<size_t>(p_.sectors), static_cast<float>(p_.clip_range_m));
  const double width = 2 * kPi / p_.sectors;
  for (size_t i = 0; i < scan.ranges_m.size(); ++i) {
    double r = scan.ranges_m[i];
    if (std::isnan(r)) continue;
    if (r == -std::numeric_limits<float>::infinity()) r = 0.0;
    r = std::min(r, p_.clip_range_m);  // +inf included
    // The beam's direction in the robot frame (the mount's offset is small next to a sector).
    const double a = wrap_angle(X_RL.yaw + scan.angle_min_rad + i * scan.angle_increment_rad);
    const int k = std::min(p_.sectors - 1, static_cast<int>((a + kPi) / width));
    out[static_cast<size_t>(k)] = std::min(out[static_cast<size_t>(k)], static_cast<float>(r));
  }
  for (auto& v : out) v = static_cast<float>(v / p_.clip_range_m);
  return out;
}

const std::vector<float>& ObservationBuilder::push(const sensors::LaserScan& scan,
                                                   const Pose2& X_RL, const Pose2& X_WR,
                                                   const Vec2& goal_W, const Pose2* X_FR) {
  const Pose2& X_F = X_FR ? *X_FR : X_WR;
  const int depth = offsets_.back() + 1;
  if (p_.motion_compensated) {
    // The returns within clip range as points in the fixed frame F; a too-close beam (-inf)
    // as a point 1 mm out along its beam, which reads ~0 m in its sector like the plain
    // sectors' 0.
    std::vector<Vec2> pts;
    pts.reserve(scan.ranges_m.size());
    const Pose2 X_FL = X_F * X_RL;
    for (size_t i = 0; i < scan.ranges_m.size(); ++i) {
      double r = scan.ranges_m[i];
      if (std::isnan(r) || r >= p_.clip_range_m) continue;  // +inf: nothing within range
      if (r < 0) r = 1e-3;
      const double a = scan.angle_min_rad + i * scan.angle_increment_rad;
      pts.push_back(X_FL.transform(Vec2{r * std::cos(a), r * std::sin(a)}));
    }
    push_frame(points_F_, std::move(pts), depth);
  } else {
    push_frame(frames_, sectors(scan, X_RL), depth);
  }
  obs_.clear();
  for (int k : offsets_) {
    const size_t i = static_cast<size_t>(k);
    // Compensated frames are pooled from the newest pose, only those the observation takes.
    const std::vector<float> fr = p_.motion_compensated ? pool(points_F_[i], X_F) : frames_[i];
    obs_.insert(obs_.end(), fr.begin(), fr.end());
  }
  if (p_.with_goal) {
    const Vec2 g = X_WR.inverse().transform(goal_W);
    obs_.push_back(static_cast<float>(std::min(1.0, std::hypot(g.x, g.y) / p_.goal_distance_max_m)));
    obs_.push_back(static_cast<float>(std::atan2(g.y, g.x) / kPi));
  }
  return obs_;
}

}  // namespace activeslam::policy
