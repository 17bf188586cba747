#pragma once
// Forward-facing pinhole RGB-D camera modelled on the Kinect of a Turtlebot2 (57 deg
// horizontal field of view), rendered from the planar world by column raycasting: one ray
// per image column finds every surface along it, and each row takes the nearest surface
// whose height covers the row's ray there, else the floor or the ceiling. Every obstacle
// class has its own height, colour palette and texture, and colours carry per-object
// jitter, Lambert shading, a little distance fog and pixel noise, so that depth has to be
// inferred from geometry (what the FCRN learns) and cannot be read off the brightness.

#include <cstdint>
#include <vector>

#include "activeslam/common/pose2.hpp"
#include "activeslam/common/rng.hpp"
#include "activeslam/sensors/lidar.hpp"

namespace activeslam::sensors {

enum class SurfaceKind : std::uint8_t { kWall, kCylinder, kBox, kPolygon, kPerson };

struct SurfaceHit {
  double distance_m = 0.0;  ///< along the ray, from its origin
  SurfaceKind kind = SurfaceKind::kWall;
  int surface_id = 0;       ///< stable per surface within a world: picks its colour
  Vec2 point_W;             ///< where the ray meets it
  Vec2 normal_W;            ///< unit, facing the ray
};

/// Every surface along a ray within max_range_m, nearest first, ignoring the robot. May stop
/// at the first wall: walls reach the ceiling, so nothing behind one is ever seen.
class SurfaceCaster {
 public:
  virtual ~SurfaceCaster() = default;
  virtual void cast_all(const Vec2& origin, double dir_x, double dir_y, double max_range_m,
                        std::vector<SurfaceHit>& hits) const = 0;
};

/// Camera settings. Heights are of the obstacles' tops above the floor.
struct CameraParams {
  int width_px = 160;
  int height_px = 128;
  double hfov_rad = 0.994837674;   ///< 57 deg, the Kinect's; square pixels
  double mount_height_m = 0.35;    ///< optical centre above the floor
  Pose2 X_RC{0.10, 0.0, 0.0};      ///< camera in the robot frame, looking along its +x
  double ceiling_height_m = 2.5;   ///< walls reach it
  double cylinder_height_m = 0.8;
  double box_height_m = 0.5;
  double polygon_height_m = 0.6;
  double person_height_m = 1.7;
  double max_depth_m = 10.0;       ///< depth is clipped here
  double noise_std = 0.03;         ///< colour noise, share of full scale (triangular, this std)
  std::uint64_t appearance_seed = 0;  ///< picks every surface's colour jitter (the world's seed)
};

/// One frame. Depth is z-depth along the optical axis (as a Kinect reports it), row-major,
/// row 0 at the top; rgb is row-major interleaved R, G, B.
struct CameraFrame {
  std::int64_t utime = 0;
  int width_px = 0, height_px = 0;
  std::vector<std::uint8_t> rgb;
  std::vector<float> depth_m;
};

class Camera {
 public:
  /// Throws std::invalid_argument on settings that make no camera.
  explicit Camera(const CameraParams& params);
  const CameraParams& params() const { return p_; }
  double fx_px() const { return f_; }  ///< focal length in pixels (fx = fy)
  double cx_px() const { return 0.5 * p_.width_px; }
  double cy_px() const { return 0.5 * p_.height_px; }

  /// Renders from robot pose X_WR. Draws exactly one random number per frame, so the noise
  /// sequence does not depend on the scene.
  void render(const Pose2& X_WR, const SurfaceCaster& caster, Rng& rng, std::int64_t utime,
              CameraFrame& out) const;

  /// The true depth alone (out.rgb is left empty): what training on true depth needs.
  void render_depth(const Pose2& X_WR, const SurfaceCaster& caster, std::int64_t utime,
                    CameraFrame& out) const;

 private:
  void draw(const Pose2& X_WR, const SurfaceCaster& caster, Rng* rng, std::int64_t utime,
            CameraFrame& out) const;
  CameraParams p_;
  double f_;
  mutable std::vector<SurfaceHit> hits_;  // per column, reused: no allocation per frame (so one Camera per thread)
};

/// Pseudo-scan settings: the rows of the image that see every obstacle class out to
/// range_m (below the lowest obstacle top, above where the floor comes nearer than range_m).
struct PseudoScanParams {
  double range_m = 3.5;            ///< the observation's clip range: farther counts as free
  double lowest_top_m = 0.5;       ///< lowest obstacle top (the boxes')
  int beams = 64;                  ///< evenly spaced in angle over the field of view
};

/// A laser scan (in the camera frame, angles increasing counter-clockwise) from a depth image
/// of `camera`'s geometry, true or predicted. Per column, over the band of rows that see
/// obstacles, the rows whose depth is nearer than the empty room's floor or ceiling by 10%
/// see an obstacle; the range is their median (the nearest obstacle, robust to a predicted
/// image's noise) when at least half the band sees one, else +inf. Ranges beyond range_m
/// are +inf. Throws std::invalid_argument when depth does not match the camera's size.
LaserScan pseudo_scan(const Camera& camera, const std::vector<float>& depth_m,
                      const PseudoScanParams& params = {}, std::int64_t utime = 0);

}  // namespace activeslam::sensors
