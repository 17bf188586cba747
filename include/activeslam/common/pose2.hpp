#pragma once
// SE(2) poses in REP-103 axes: metres, radians, yaw counter-clockwise.
// Monogram names follow Drake: X_AB is frame B expressed in frame A.

#include <cmath>

namespace activeslam {

constexpr double kPi = 3.14159265358979323846;

/// Wraps an angle to [-pi, pi).
inline double wrap_angle(double a_rad) {
  a_rad = std::fmod(a_rad + kPi, 2.0 * kPi);
  if (a_rad < 0.0) a_rad += 2.0 * kPi;
  return a_rad - kPi;
}

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

struct Pose2 {
  double x = 0.0;    ///< m
  double y = 0.0;    ///< m
  double yaw = 0.0;  ///< rad, counter-clockwise, wrapped to [-pi, pi)

  /// this * other: expresses `other` (given in this frame) in this pose's parent frame.
  Pose2 operator*(const Pose2& other) const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    return {x + c * other.x - s * other.y, y + s * other.x + c * other.y,
            wrap_angle(yaw + other.yaw)};
  }

  Pose2 inverse() const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    return {-c * x - s * y, s * x - c * y, wrap_angle(-yaw)};
  }

  /// Transforms a point given in this frame into the parent frame.
  Vec2 transform(const Vec2& p) const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    return {x + c * p.x - s * p.y, y + s * p.x + c * p.y};
  }
};

inline double distance(const Vec2& a, const Vec2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

}  // namespace activeslam
