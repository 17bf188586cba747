#include "activeslam/policy/observation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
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

// An odd degree-13 polynomial for atan on [0, 1] (least-squares fit; observation_test checks
// the error bound), several times cheaper than std::atan2. pool() trusts it only away from
// sector edges, where an error this small cannot change the sector. Without branches, so that
// pool()'s loop vectorises (and the octant, a coin toss per point, mispredicts nothing).
// NaN at (0, 0).
inline double atan2_poly(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const double t = std::min(ax, ay) / std::max(ax, ay), s = t * t;
  double a = t * (0.9999961115619088 +
                  s * (-0.3331736807163941 +
                       s * (0.1980781563002169 +
                            s * (-0.13233342169402157 +
                                 s * (0.07962367186755026 +
                                      s * (-0.033604219136939756 + s * 0.006811792604804866))))));
  a += static_cast<double>(ay > ax) * (kPi / 2 - 2 * a);
  a += static_cast<double>(x < 0) * (kPi - 2 * a);
  return std::copysign(a, y);
}

// pool()'s first pass: every point in the robot frame, its squared distance, and its sector
// (as a double) where the polynomial decides it, -1 where std::atan2 must: within `edge` of a
// sector's edge, out of range or NaN (a point at the robot's origin). Cloned for AVX2 (4
// doubles per vector instead of SSE2's 2; the clone is chosen when the program loads, on the
// machine that runs it). No FMA in either clone: the positions must round exactly as the
// reference's plain multiply-adds do, since std::atan2 decides the points on sector edges
// from them.
__attribute__((target_clones("avx2", "default")))
void project_points(const Vec2* points_F, size_t m, double tx, double ty, double c, double s,
                    double per_width, double edge, double sectors, double* qx, double* qy,
                    double* d2, double* k) {
  for (size_t j = 0; j < m; ++j) {
    const Vec2& q_F = points_F[j];
    qx[j] = tx + c * q_F.x - s * q_F.y;  // X_RF.transform
    qy[j] = ty + s * q_F.x + c * q_F.y;
    d2[j] = qx[j] * qx[j] + qy[j] * qy[j];
    const double f = (atan2_poly(qy[j], qx[j]) + kPi) * per_width;
    const bool in = f >= 0 && f < sectors;  // false for NaN
    const double g = in ? f : 0.5;
    const double kf = std::floor(g);  // g >= 0: the int cast's value
    const double frac = g - kf;
    k[j] = in && frac >= edge && frac <= 1 - edge ? kf : -1.0;
  }
}

}  // namespace

double detail::approx_atan2(double y, double x) {
  return x == 0 && y == 0 ? std::atan2(y, x) : atan2_poly(y, x);
}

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

void ObservationBuilder::pool(const std::vector<Vec2>& points_F, const Pose2& X_FR,
                              float* out) {
  // The same sectors and values as min over points of hypot / clip_range_m, with the sector
  // of each point from atan2 (the reference in tests/policy/reference_observation.hpp,
  // which observation_test holds this to, float for float): the nearest point of each sector
  // is found on squared distances, and std::atan2 runs only for points within kEdge_rad of a
  // sector's edge. Squared distances order two points differently from hypot only when their
  // distances agree to within a double's rounding.
  constexpr double kEdge_rad = 1e-5;  // 40x atan2_poly's error
  const Pose2 X_RF = X_FR.inverse();
  const double width = 2 * kPi / p_.sectors;
  const double per_width = 1.0 / width, edge = kEdge_rad * per_width;
  const double clip2 = p_.clip_range_m * p_.clip_range_m;
  const double c = std::cos(X_RF.yaw), s = std::sin(X_RF.yaw);
  // First every point's position, squared distance and sector, in a loop without branches:
  // the polynomial's latency overlaps across points.
  const size_t m = points_F.size();
  scratch_.resize(4 * m);
  double* const qx = scratch_.data();
  double* const qy = qx + m;
  double* const d2 = qy + m;
  double* const kd = d2 + m;
  project_points(points_F.data(), m, X_RF.x, X_RF.y, c, s, per_width, edge, p_.sectors, qx, qy,
                 d2, kd);
  const size_t n = static_cast<size_t>(p_.sectors);
  best_d2_.assign(n, std::numeric_limits<double>::infinity());
  best_.assign(n, 0);
  for (size_t j = 0; j < m; ++j) {
    if (d2[j] >= clip2) continue;
    int k = static_cast<int>(kd[j]);
    if (k < 0) k = static_cast<int>((std::atan2(qy[j], qx[j]) + kPi) / width);
    const size_t i = static_cast<size_t>(std::clamp(k, 0, p_.sectors - 1));
    if (d2[j] < best_d2_[i]) {
      best_d2_[i] = d2[j];
      best_[i] = j;
    }
  }
  for (size_t i = 0; i < n; ++i) {
    out[i] = 1.0f;
    if (best_d2_[i] == std::numeric_limits<double>::infinity()) continue;
    const double r = std::hypot(qx[best_[i]], qy[best_[i]]);
    if (r < p_.clip_range_m) out[i] = static_cast<float>(r / p_.clip_range_m);
  }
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
    const double c = std::cos(X_FL.yaw), s = std::sin(X_FL.yaw);  // X_FL.transform, hoisted
    const size_t n = scan.ranges_m.size();
    if (beam_dirs_.size() != n || beam_angle_min_rad_ != scan.angle_min_rad ||
        beam_increment_rad_ != scan.angle_increment_rad) {
      beam_dirs_.resize(n);
      for (size_t i = 0; i < n; ++i) {
        const double a = scan.angle_min_rad + i * scan.angle_increment_rad;
        beam_dirs_[i] = {std::cos(a), std::sin(a)};
      }
      beam_angle_min_rad_ = scan.angle_min_rad;
      beam_increment_rad_ = scan.angle_increment_rad;
    }
    for (size_t i = 0; i < n; ++i) {
      double r = scan.ranges_m[i];
      if (std::isnan(r) || r >= p_.clip_range_m) continue;  // +inf: nothing within range
      if (r < 0) r = 1e-3;
      const Vec2 q_L{r * beam_dirs_[i].x, r * beam_dirs_[i].y};
      pts.push_back({X_FL.x + c * q_L.x - s * q_L.y, X_FL.y + s * q_L.x + c * q_L.y});
    }
    push_frame(points_F_, std::move(pts), depth);
  } else {
    push_frame(frames_, sectors(scan, X_RL), depth);
  }
  obs_.resize(static_cast<size_t>(size()));
  float* slot = obs_.data();
  for (int k : offsets_) {
    const size_t i = static_cast<size_t>(k);
    // Compensated frames are pooled from the newest pose, only those the observation takes.
    if (p_.motion_compensated)
      pool(points_F_[i], X_F, slot);
    else
      std::copy(frames_[i].begin(), frames_[i].end(), slot);
    slot += p_.sectors;
  }
  if (p_.with_goal) {
    const Vec2 g = X_WR.inverse().transform(goal_W);
    slot[0] = static_cast<float>(std::min(1.0, std::hypot(g.x, g.y) / p_.goal_distance_max_m));
    slot[1] = static_cast<float>(std::atan2(g.y, g.x) / kPi);
  }
  return obs_;
}

}  // namespace activeslam::policy
