#include "activeslam/sensors/camera.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace activeslam::sensors {

namespace {

std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

double unit(std::uint64_t h, int shift) { return static_cast<double>((h >> shift) & 0xffff) / 65535.0; }

struct Rgb {
  double r, g, b;
};

// Base colours per class; each surface jitters its own around them.
Rgb palette(SurfaceKind k) {
  switch (k) {
    case SurfaceKind::kWall: return {0.78, 0.74, 0.66};
    case SurfaceKind::kCylinder: return {0.25, 0.45, 0.75};
    case SurfaceKind::kBox: return {0.70, 0.45, 0.20};
    case SurfaceKind::kPolygon: return {0.35, 0.65, 0.35};
    case SurfaceKind::kPerson: return {0.75, 0.25, 0.30};
  }
  return {0.5, 0.5, 0.5};
}

double surface_height(const CameraParams& p, SurfaceKind k) {
  switch (k) {
    case SurfaceKind::kWall: return p.ceiling_height_m;
    case SurfaceKind::kCylinder: return p.cylinder_height_m;
    case SurfaceKind::kBox: return p.box_height_m;
    case SurfaceKind::kPolygon: return p.polygon_height_m;
    case SurfaceKind::kPerson: return p.person_height_m;
  }
  return p.ceiling_height_m;
}

// Depth of the empty room along a row whose ray falls yd per unit forward (down positive):
// the floor below the horizon, the ceiling above, max_depth_m on it.
double empty_room_depth(const CameraParams& p, double yd) {
  if (yd > 0.0) return p.mount_height_m / yd;
  if (yd < 0.0) return (p.ceiling_height_m - p.mount_height_m) / -yd;
  return p.max_depth_m;
}

std::uint8_t to_byte(double v) {
  return static_cast<std::uint8_t>(std::clamp(v, 0.0, 1.0) * 255.0 + 0.5);
}

}  // namespace

Camera::Camera(const CameraParams& p) : p_(p) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("camera: " + what); };
  if (p.width_px < 2 || p.height_px < 2 || p.width_px > 4096 || p.height_px > 4096)
    bad("width_px and height_px must be in [2, 4096], got " + std::to_string(p.width_px) + "x" +
        std::to_string(p.height_px));
  if (!(p.hfov_rad > 0.05 && p.hfov_rad < 3.0)) bad("hfov_rad must be in (0.05, 3), got " + std::to_string(p.hfov_rad));
  if (!(p.mount_height_m > 0.0 && p.mount_height_m < p.ceiling_height_m))
    bad("mount_height_m must be in (0, ceiling_height_m), got " + std::to_string(p.mount_height_m));
  for (double h : {p.cylinder_height_m, p.box_height_m, p.polygon_height_m, p.person_height_m})
    if (!(h > 0.0 && h <= p.ceiling_height_m)) bad("obstacle heights must be in (0, ceiling_height_m], got " + std::to_string(h));
  if (!(p.max_depth_m > 0.0) || !std::isfinite(p.max_depth_m)) bad("max_depth_m must be positive, got " + std::to_string(p.max_depth_m));
  if (!(p.noise_std >= 0.0 && p.noise_std < 1.0)) bad("noise_std must be in [0, 1), got " + std::to_string(p.noise_std));
  f_ = 0.5 * p.width_px / std::tan(0.5 * p.hfov_rad);
}

void Camera::render(const Pose2& X_WR, const SurfaceCaster& caster, Rng& rng, std::int64_t utime,
                    CameraFrame& out) const {
  draw(X_WR, caster, &rng, utime, out);
}

void Camera::render_depth(const Pose2& X_WR, const SurfaceCaster& caster, std::int64_t utime,
                          CameraFrame& out) const {
  draw(X_WR, caster, nullptr, utime, out);
}

void Camera::draw(const Pose2& X_WR, const SurfaceCaster& caster, Rng* rng, std::int64_t utime,
                  CameraFrame& out) const {
  const int W = p_.width_px, H = p_.height_px;
  out.utime = utime;
  out.width_px = W;
  out.height_px = H;
  if (rng) out.rgb.resize(static_cast<size_t>(W) * H * 3);
  else out.rgb.clear();
  out.depth_m.resize(static_cast<size_t>(W) * H);
  const Pose2 X_WC = X_WR * p_.X_RC;
  const double c = std::cos(X_WC.yaw), s = std::sin(X_WC.yaw);
  const Vec2 origin{X_WC.x, X_WC.y};
  const double hc = p_.mount_height_m;
  // Triangular noise (sum of two uniforms) with std noise_std: one draw per frame seeds it.
  const std::uint64_t frame_key = rng ? static_cast<std::uint64_t>(rng->uniform() * 0x1.0p53) : 0;
  const double noise_amp = p_.noise_std * std::sqrt(6.0);
  const std::uint64_t look = splitmix(p_.appearance_seed ^ 0x5bd1e995ULL);
  const double floor_tile_m = 0.5 + 0.3 * unit(look, 0);
  const Rgb floor_a{0.42 + 0.15 * unit(look, 16), 0.38 + 0.15 * unit(look, 32), 0.32 + 0.1 * unit(look, 48)};
  const Rgb floor_b{floor_a.r * 0.75, floor_a.g * 0.75, floor_a.b * 0.8};

  for (int u = 0; u < W; ++u) {
    // Camera frame: +x forward, +y left (REP-103); image column u grows to the right.
    const double xr = -(u + 0.5 - cx_px()) / f_;  // left per unit forward
    const double n = std::sqrt(1.0 + xr * xr);
    const double dx = (c - s * xr) / n, dy = (s + c * xr) / n;  // unit ray in the world
    const double max_range = p_.max_depth_m * n;
    caster.cast_all(origin, dx, dy, max_range, hits_);
    for (int v = 0; v < H; ++v) {
      const double yd = (v + 0.5 - cy_px()) / f_;  // down per unit forward
      double z = empty_room_depth(p_, yd);
      const SurfaceHit* seen = nullptr;
      for (const SurfaceHit& h : hits_) {
        const double zh = h.distance_m / n;
        if (zh >= z) break;
        const double height = hc - yd * zh;
        if (height >= 0.0 && height <= surface_height(p_, h.kind)) {
          seen = &h;
          z = zh;
          break;
        }
      }
      z = std::min(z, p_.max_depth_m);
      const size_t i = static_cast<size_t>(v) * W + u;
      out.depth_m[i] = static_cast<float>(z);
      if (!rng) continue;

      Rgb col;
      double shade;
      if (seen) {
        const std::uint64_t hs = splitmix(look ^ (static_cast<std::uint64_t>(seen->surface_id) * 0x9e37ULL));
        const Rgb base = palette(seen->kind);
        const double j = 0.6 + 0.6 * unit(hs, 0);  // per-surface brightness jitter
        col = {base.r * j + 0.15 * (unit(hs, 16) - 0.5), base.g * j + 0.15 * (unit(hs, 32) - 0.5),
               base.b * j + 0.15 * (unit(hs, 48) - 0.5)};
        // Texture: stripes along the surface and bands up it, each surface its own period.
        const Vec2 t{-seen->normal_W.y, seen->normal_W.x};
        const double along = seen->point_W.x * t.x + seen->point_W.y * t.y;
        const double up = hc - yd * z;
        const double period = 0.2 + 0.4 * unit(hs, 8);
        const double tex = 0.85 + 0.15 * std::sin(6.2831853 * along / period) *
                                      (std::fmod(std::floor(up / 0.3), 2.0) == 0.0 ? 1.0 : -0.6);
        const double lambert = std::abs(seen->normal_W.x * dx + seen->normal_W.y * dy);
        shade = tex * (0.45 + 0.55 * lambert);
      } else if (yd > 0.0) {
        // Floor tiles in world coordinates.
        const double fx = X_WC.x + dx * z * n, fy = X_WC.y + dy * z * n;
        const bool odd = (static_cast<long>(std::floor(fx / floor_tile_m)) +
                          static_cast<long>(std::floor(fy / floor_tile_m))) & 1L;
        col = odd ? floor_a : floor_b;
        shade = 1.0;
      } else {
        col = {0.88, 0.88, 0.9};
        shade = 1.0;
      }
      const double fog = 1.0 / (1.0 + 0.04 * z);
      std::uint64_t hn = splitmix(frame_key ^ (static_cast<std::uint64_t>(i) * 0xd1b54a32d192ed03ULL));
      auto noise = [&](int k) { return noise_amp * (unit(hn, k) + unit(hn, k + 8) - 1.0); };
      std::uint8_t* px = &out.rgb[i * 3];
      px[0] = to_byte(col.r * shade * fog + noise(0));
      px[1] = to_byte(col.g * shade * fog + noise(16));
      px[2] = to_byte(col.b * shade * fog + noise(32));
    }
  }
}

LaserScan pseudo_scan(const Camera& camera, const std::vector<float>& depth_m,
                      const PseudoScanParams& sp, std::int64_t utime) {
  const CameraParams& p = camera.params();
  const int W = p.width_px, H = p.height_px;
  if (depth_m.size() != static_cast<size_t>(W) * H)
    throw std::invalid_argument("pseudo_scan: depth image has " + std::to_string(depth_m.size()) +
                                " pixels, the camera " + std::to_string(W) + "x" + std::to_string(H));
  if (sp.beams < 2) throw std::invalid_argument("pseudo_scan: beams must be >= 2, got " + std::to_string(sp.beams));
  if (!(sp.range_m > 0.0)) throw std::invalid_argument("pseudo_scan: range_m must be positive");
  const double f = camera.fx_px(), cy = camera.cy_px(), hc = p.mount_height_m;
  // Rows below the lowest obstacle top at range_m and above where the floor is nearer.
  const double yd_top = -std::max(0.0, sp.lowest_top_m - hc) / sp.range_m;
  const double yd_bottom = hc / sp.range_m;
  const int v0 = std::clamp(static_cast<int>(std::ceil(cy + yd_top * f - 0.5)), 0, H - 1);
  const int v1 = std::clamp(static_cast<int>(std::floor(cy + yd_bottom * f - 0.5)), v0, H - 1);
  const int band = v1 - v0 + 1;

  // Per column, the range along its ray (+inf: nothing within range_m).
  std::vector<double> col_range(static_cast<size_t>(W), std::numeric_limits<double>::infinity());
  std::vector<float> seen;
  seen.reserve(static_cast<size_t>(band));
  for (int u = 0; u < W; ++u) {
    seen.clear();
    for (int v = v0; v <= v1; ++v) {
      const double yd = (v + 0.5 - cy) / f;
      const double empty = empty_room_depth(p, yd);
      const float z = depth_m[static_cast<size_t>(v) * W + u];
      if (std::isfinite(z) && z > 0.0f && z < 0.9 * std::min(empty, p.max_depth_m)) seen.push_back(z);
    }
    if (2 * static_cast<int>(seen.size()) < band) continue;
    std::nth_element(seen.begin(), seen.begin() + seen.size() / 2, seen.end());
    const double xr = -(u + 0.5 - camera.cx_px()) / f;
    const double r = seen[seen.size() / 2] * std::sqrt(1.0 + xr * xr);
    if (r <= sp.range_m) col_range[static_cast<size_t>(u)] = r;
  }

  // Evenly spaced beams from right (-hfov/2) to left; each takes its nearest column.
  LaserScan scan;
  scan.utime = utime;
  const double half = std::atan((0.5 * W - 0.5) / f);
  scan.angle_min_rad = -half;
  scan.angle_increment_rad = 2.0 * half / (sp.beams - 1);
  scan.range_min_m = 0.0;
  scan.range_max_m = sp.range_m;
  scan.ranges_m.resize(static_cast<size_t>(sp.beams));
  for (int b = 0; b < sp.beams; ++b) {
    const double a = scan.angle_min_rad + b * scan.angle_increment_rad;
    const int u = std::clamp(static_cast<int>(std::lround(camera.cx_px() - f * std::tan(a) - 0.5)), 0, W - 1);
    scan.ranges_m[static_cast<size_t>(b)] = static_cast<float>(col_range[static_cast<size_t>(u)]);
  }
  return scan;
}

}  // namespace activeslam::sensors
