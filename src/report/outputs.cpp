#include "activeslam/report/outputs.hpp"

#include "activeslam/report/live_view.hpp"
#include "activeslam/bus/channels.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/highgui.hpp>
#include <opencv2/imgproc.hpp>

#include <map>
#include <optional>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <stdexcept>

namespace activeslam::report {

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

namespace {
// map_server's trinary interpretation: p > occupied_thresh is occupied, p < free_thresh free.
constexpr double kOccupiedThresh = 0.65;
constexpr double kFreeThresh = 0.196;

unsigned char pgm_value(std::int8_t v) {
  if (v < 0) return 205;
  if (v >= kOccupiedThresh * 100) return 0;
  if (v <= kFreeThresh * 100) return 254;
  return static_cast<unsigned char>(std::lround(254.0 * (100 - v) / 100.0));
}
}  // namespace

void write_map(const std::string& dir, const slam::OccupancyGrid& g, const std::string& stem) {
  const std::string pgm = dir + "/" + stem + ".pgm";
  cv::Mat img(g.height, g.width, CV_8UC1);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) img.at<unsigned char>(g.height - 1 - y, x) = pgm_value(g.at(x, y));
  {
    std::ofstream out(pgm, std::ios::binary);
    out << "P5\n# activeslam occupancy grid\n" << g.width << ' ' << g.height << "\n255\n";
    out.write(reinterpret_cast<const char*>(img.data), static_cast<std::streamsize>(img.total()));
    if (!out) throw std::runtime_error("cannot write " + pgm);
  }
  const std::string yaml = dir + "/" + stem + ".yaml";
  {
    std::ofstream out(yaml);
    out << std::setprecision(9) << "image: " << stem << ".pgm\n"
        << "resolution: " << g.resolution_m << "\n"
        << "origin: [" << g.origin_x_m << ", " << g.origin_y_m << ", 0.0]\n"
        << "negate: 0\n"
        << "occupied_thresh: " << kOccupiedThresh << "\n"
        << "free_thresh: " << kFreeThresh << "\n";
    if (!out) throw std::runtime_error("cannot write " + yaml);
  }
  const std::string png = dir + "/" + stem + ".png";
  if (!cv::imwrite(png, img)) throw std::runtime_error("cannot write " + png);
}

namespace {

// World metres to image pixels: y up in the world, down in the image.
struct Canvas {
  double scale, x0, y0;
  int height;
  cv::Point px(const Vec2& p) const {
    return {static_cast<int>(std::lround((p.x - x0) * scale)),
            static_cast<int>(std::lround(height - (p.y - y0) * scale))};
  }
};

void dashed(cv::Mat& img, cv::Point a, cv::Point b, const cv::Scalar& c, int thick) {
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  const int n = std::max(1, static_cast<int>(len / 8));
  for (int k = 0; k < n; k += 2) {
    const double f0 = static_cast<double>(k) / n, f1 = std::min(1.0, (k + 1.0) / n);
    cv::line(img, {static_cast<int>(a.x + f0 * (b.x - a.x)), static_cast<int>(a.y + f0 * (b.y - a.y))},
             {static_cast<int>(a.x + f1 * (b.x - a.x)), static_cast<int>(a.y + f1 * (b.y - a.y))}, c,
             thick, cv::LINE_AA);
  }
}

void polyline(cv::Mat& img, const Canvas& cv_, const std::vector<Pose2>& poses,
              const cv::Scalar& c, int thick) {
  std::vector<cv::Point> pts;
  for (const auto& p : poses) pts.push_back(cv_.px({p.x, p.y}));
  if (pts.size() >= 2) cv::polylines(img, pts, false, c, thick, cv::LINE_AA);
}

}  // namespace

cv::Mat render_world(const sim::WorldSpec& w, const slam::OccupancyGrid* map, Canvas& c) {
  const double margin = 0.4, scale = 100.0;  // px per metre
  c = Canvas{scale, -margin, -margin,
             static_cast<int>(std::lround((w.room.height_m + 2 * margin) * scale))};
  cv::Mat img(c.height, static_cast<int>(std::lround((w.room.width_m + 2 * margin) * scale)),
              CV_8UC3, cv::Scalar(255, 255, 255));
  if (map) {
    // Each map cell as a filled square: unknown grey, free white, occupied black.
    for (int y = 0; y < map->height; ++y)
      for (int x = 0; x < map->width; ++x) {
        const unsigned char v = pgm_value(map->at(x, y));
        if (v == 254) continue;
        const Vec2 lo{map->origin_x_m + x * map->resolution_m, map->origin_y_m + y * map->resolution_m};
        const Vec2 hi{lo.x + map->resolution_m, lo.y + map->resolution_m};
        cv::rectangle(img, c.px({lo.x, hi.y}), c.px({hi.x, lo.y}), cv::Scalar(v, v, v), cv::FILLED);
      }
  }
  const cv::Scalar obstacle(200, 120, 0), person(180, 0, 180);
  cv::rectangle(img, c.px({0, w.room.height_m}), c.px({w.room.width_m, 0}), obstacle, 2);
  for (const auto& wall : w.walls) cv::line(img, c.px(wall.from), c.px(wall.to), obstacle, 2);
  for (const auto& o : w.obstacles) {
    switch (o.type) {
      case sim::ObstacleType::kCylinder:
        cv::circle(img, c.px(o.center), static_cast<int>(o.radius_m * scale), obstacle, 2, cv::LINE_AA);
        break;
      case sim::ObstacleType::kBox: {
        std::vector<cv::Point> pts;
        const double cy = std::cos(o.yaw_rad), sy = std::sin(o.yaw_rad);
        for (const auto& [sx, sz] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
          const double dx = sx * o.size_m.x / 2, dy = sz * o.size_m.y / 2;
          pts.push_back(c.px({o.center.x + cy * dx - sy * dy, o.center.y + sy * dx + cy * dy}));
        }
        cv::polylines(img, pts, true, obstacle, 2, cv::LINE_AA);
        break;
      }
      case sim::ObstacleType::kPolygon: {
        std::vector<cv::Point> pts;
        for (const auto& p : o.points) pts.push_back(c.px(p));
        cv::polylines(img, pts, true, obstacle, 2, cv::LINE_AA);
        break;
      }
      case sim::ObstacleType::kPerson:
        for (size_t k = 0; k + 1 < o.path.size(); ++k) dashed(img, c.px(o.path[k]), c.px(o.path[k + 1]), person, 2);
        if (o.mode == sim::PathMode::kLoop && o.path.size() > 2)
          dashed(img, c.px(o.path.back()), c.px(o.path.front()), person, 2);
        if (!o.path.empty())
          cv::circle(img, c.px(o.path.front()), static_cast<int>(o.radius_m * scale), person, 1, cv::LINE_AA);
        break;
    }
  }
  return img;
}

void write_trajectory_png(const std::string& path, const sim::WorldSpec& w,
                          const slam::OccupancyGrid* map, const std::vector<Pose2>& truth,
                          const std::vector<Pose2>& est) {
  Canvas c{};
  cv::Mat img = render_world(w, map, c);
  const cv::Scalar red(0, 0, 220), blue(220, 90, 0), green(0, 160, 0), obstacle(200, 120, 0),
      person(180, 0, 180);
  polyline(img, c, est, blue, 2);
  polyline(img, c, truth, red, 2);
  cv::circle(img, c.px({w.robot.start.x, w.robot.start.y}), static_cast<int>(w.robot.radius_m * c.scale),
             green, cv::FILLED, cv::LINE_AA);
  if (w.has_goal) {
    cv::circle(img, c.px(w.goal.position), static_cast<int>(w.goal.tolerance_m * c.scale), green, 2, cv::LINE_AA);
    cv::drawMarker(img, c.px(w.goal.position), green, cv::MARKER_CROSS, 16, 2);
  }
  cv::rectangle(img, {2, 2}, {150, 98}, cv::Scalar(255, 255, 255), cv::FILLED);
  cv::rectangle(img, {2, 2}, {150, 98}, cv::Scalar(120, 120, 120), 1);
  int y = 18;
  for (const auto& [label, col] : {std::pair<const char*, cv::Scalar>{"ground truth", red},
                                   {"SLAM estimate", blue}, {"obstacles", obstacle},
                                   {"person route", person}, {"start / goal", green}}) {
    cv::line(img, {8, y - 5}, {30, y - 5}, col, 3);
    cv::putText(img, label, {36, y}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    y += 18;
  }
  if (!cv::imwrite(path, img)) throw std::runtime_error("cannot write " + path);
}

void write_camera_png(const std::string& path, const std::vector<CameraSnapshot>& frames,
                      double depth_max_m) {
  if (frames.empty()) throw std::runtime_error(path + ": no camera frames to write");
  const int W = frames[0].width_px, H = frames[0].height_px, scale = 2, label = 22, gap = 6;
  cv::Mat img(static_cast<int>(frames.size()) * (H * scale + label) + label,
              3 * W * scale + 2 * gap, CV_8UC3, cv::Scalar(255, 255, 255));
  const char* titles[] = {"RGB", "true depth", "predicted depth (FCRN)"};
  for (int k = 0; k < 3; ++k)
    cv::putText(img, titles[k], {k * (W * scale + gap) + 4, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  auto depth_image = [&](const std::vector<float>& d) {
    cv::Mat g(H, W, CV_8U);
    for (int i = 0; i < W * H; ++i)
      g.data[i] = static_cast<std::uint8_t>(std::clamp(d[static_cast<size_t>(i)] / depth_max_m, 0.0, 1.0) * 255.0);
    cv::Mat c;
    cv::applyColorMap(g, c, cv::COLORMAP_VIRIDIS);
    return c;
  };
  for (size_t r = 0; r < frames.size(); ++r) {
    const CameraSnapshot& f = frames[r];
    if (f.width_px != W || f.height_px != H || f.rgb.size() != static_cast<size_t>(W) * H * 3 ||
        f.true_depth_m.size() != static_cast<size_t>(W) * H || f.predicted_depth_m.size() != static_cast<size_t>(W) * H)
      throw std::runtime_error(path + ": camera frame of step " + std::to_string(f.step) + " is incomplete");
    cv::Mat rgb(H, W, CV_8UC3, const_cast<std::uint8_t*>(f.rgb.data())), bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    const cv::Mat tiles[] = {bgr, depth_image(f.true_depth_m), depth_image(f.predicted_depth_m)};
    const int y0 = label + static_cast<int>(r) * (H * scale + label);
    for (int k = 0; k < 3; ++k) {
      cv::Mat big;
      cv::resize(tiles[k], big, {W * scale, H * scale}, 0, 0, cv::INTER_NEAREST);
      big.copyTo(img(cv::Rect(k * (W * scale + gap), y0, W * scale, H * scale)));
    }
    cv::putText(img, "step " + std::to_string(f.step) + "   depth 0 (dark) to " +
                         std::to_string(static_cast<int>(depth_max_m)) + " m (yellow)",
                {4, y0 + H * scale + 16}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  if (!cv::imwrite(path, img)) throw std::runtime_error("cannot write " + path);
}

void write_actions_png(const std::string& path, const std::vector<int>& actions,
                       const std::vector<std::string>& modes, double dt_s,
                       const std::vector<std::string>& action_labels) {
  // The paper's table beside the rows: v and omega in the paper's terms.
  static const std::vector<std::string> paper = {
      "0.4 m/s, +pi/6",  "0.4 m/s, +pi/12", "0.4 m/s, 0", "0.4 m/s, -pi/12", "0.4 m/s, -pi/6",
      "0.2 m/s, +pi/6",  "0.2 m/s, +pi/12", "0.2 m/s, 0", "0.2 m/s, -pi/12", "0.2 m/s, -pi/6"};
  const std::vector<std::string>& table = action_labels.empty() ? paper : action_labels;
  const int rows = static_cast<int>(table.size());
  const int left = 60, right = 200, top = 20, bottom = 40, row = 22;
  const int n = static_cast<int>(actions.size());
  const int plot_w = std::max(300, std::min(1600, n * 4));
  cv::Mat img(top + rows * row + bottom, left + plot_w + right, CV_8UC3, cv::Scalar(255, 255, 255));
  static const cv::Scalar palette[] = {{0, 140, 0}, {200, 90, 0}, {0, 0, 200}, {160, 0, 160}, {0, 140, 200}};
  std::map<std::string, cv::Scalar> colour;
  auto y_of = [&](int a) { return top + a * row + row / 2; };
  cv::putText(img, "action", {4, top - 6}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  for (int a = 0; a < rows; ++a) {
    cv::line(img, {left, y_of(a)}, {left + plot_w, y_of(a)}, cv::Scalar(230, 230, 230), 1);
    cv::putText(img, std::to_string(a + 1), {left - 28, y_of(a) + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  for (int a = 0; a < rows; ++a)
    cv::putText(img, table[static_cast<size_t>(a)], {left + plot_w + 10, y_of(a) + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  cv::Point prev{-1, -1};
  for (int i = 0; i < n; ++i) {
    const std::string& m = i < static_cast<int>(modes.size()) ? modes[i] : std::string("?");
    if (!colour.count(m)) colour[m] = palette[colour.size() % 5];
    const int x = left + (n > 1 ? i * plot_w / (n - 1) : 0);
    if (actions[i] < 0 || actions[i] >= rows) {  // a continuous command: a tick at the bottom
      cv::line(img, {x, top + rows * row + 2}, {x, top + rows * row + 8}, colour[m], 1);
      prev = {-1, -1};
      continue;
    }
    const cv::Point p{x, y_of(actions[i])};
    if (prev.x >= 0) cv::line(img, prev, p, cv::Scalar(190, 190, 190), 1, cv::LINE_AA);
    cv::circle(img, p, 3, colour[m], cv::FILLED, cv::LINE_AA);
    prev = p;
  }
  const double t_end = n * dt_s;
  for (int k = 0; k <= 5; ++k) {
    const int x = left + k * plot_w / 5;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f s", t_end * k / 5);
    cv::putText(img, buf, {x - 10, top + rows * row + 24}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  int lx = left;
  for (const auto& [m, col] : colour) {
    cv::circle(img, {lx + 5, top + rows * row + 34}, 4, col, cv::FILLED);
    cv::putText(img, m, {lx + 14, top + rows * row + 38}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
    lx += 20 + 9 * static_cast<int>(m.size());
  }
  if (!cv::imwrite(path, img)) throw std::runtime_error("cannot write " + path);
}

void write_coverage_png(const std::string& path, const std::vector<double>& t_s,
                        const std::vector<double>& coverage, const std::vector<double>& precision,
                        double target) {
  const int left = 50, right = 20, top = 20, bottom = 50, plot_w = 600, plot_h = 300;
  cv::Mat img(top + plot_h + bottom, left + plot_w + right, CV_8UC3, cv::Scalar(255, 255, 255));
  const double t_end = t_s.empty() ? 1.0 : std::max(1.0, t_s.back());
  const auto pt = [&](double t, double v) {
    return cv::Point(left + static_cast<int>(std::lround(t / t_end * plot_w)),
                     top + plot_h - static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * plot_h)));
  };
  const auto text = [&](const std::string& s, cv::Point at, const cv::Scalar& c) {
    cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, 0.4, c, 1, cv::LINE_AA);
  };
  for (int k = 0; k <= 4; ++k) {
    const double v = k / 4.0;
    cv::line(img, pt(0, v), pt(t_end, v), cv::Scalar(230, 230, 230), 1);
    char buf[16];
    std::snprintf(buf, sizeof buf, "%.2f", v);
    text(buf, {4, pt(0, v).y + 4}, cv::Scalar(0, 0, 0));
  }
  for (int k = 0; k <= 5; ++k) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f s", t_end * k / 5);
    text(buf, {pt(t_end * k / 5, 0).x - 10, top + plot_h + 18}, cv::Scalar(0, 0, 0));
  }
  if (target > 0)
    for (int x = 0; x < plot_w; x += 12)
      cv::line(img, {left + x, pt(0, target).y}, {left + std::min(plot_w, x + 6), pt(0, target).y},
               cv::Scalar(120, 120, 120), 1);
  const auto curve = [&](const std::vector<double>& v, const cv::Scalar& c) {
    for (size_t i = 1; i < std::min(v.size(), t_s.size()); ++i)
      cv::line(img, pt(t_s[i - 1], v[i - 1]), pt(t_s[i], v[i]), c, 2, cv::LINE_AA);
  };
  const cv::Scalar blue(200, 90, 0), red(0, 0, 200);
  curve(coverage, blue);
  curve(precision, red);
  text("coverage of the reachable free area", {left, top + plot_h + 38}, blue);
  text("map precision", {left + 300, top + plot_h + 38}, red);
  if (!cv::imwrite(path, img)) throw std::runtime_error("cannot write " + path);
}

// --- the live view ------------------------------------------------------------------------

bool can_open_window() {
  try {
    cv::namedWindow("activeslam-probe", cv::WINDOW_AUTOSIZE);
    cv::destroyWindow("activeslam-probe");
    return true;
  } catch (const cv::Exception&) {
    return false;
  }
}

struct LiveView::Impl {
  sim::WorldSpec world;
  std::string snapshot;
  std::optional<slam::OccupancyGrid> map;
  std::optional<activeslam::laser_scan_t> scan;
  std::vector<Pose2> path;
  std::string mode = "-";
  cv::Mat frame;
};

LiveView::LiveView(bus::Bus& b, const sim::WorldSpec& world, const std::string& snapshot)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.world = world;
  m.snapshot = snapshot;
  namespace ch = bus::channel;
  b.subscribe<activeslam::occupancy_grid_t>(ch::kMap, [this](const activeslam::occupancy_grid_t& g) {
    impl_->map = bus::from_lcm(g);
  });
  b.subscribe<activeslam::laser_scan_t>(ch::kScan, [this](const activeslam::laser_scan_t& s) { impl_->scan = s; });
  b.subscribe<activeslam::pose_estimate_t>(ch::kPose, [this](const activeslam::pose_estimate_t& p) {
    impl_->path.push_back(bus::pose_of(p));
  });
  b.subscribe<activeslam::policy_decision_t>(ch::kPolicy, [this](const activeslam::policy_decision_t& p) {
    impl_->mode = p.mode;
  });
  cv::namedWindow("activeslam", cv::WINDOW_AUTOSIZE);
}

LiveView::~LiveView() {
  try {
    cv::destroyAllWindows();
  } catch (...) {
  }
}

void LiveView::draw(int step, double t_s) {
  Impl& m = *impl_;
  Canvas c{};
  cv::Mat img = render_world(m.world, m.map ? &*m.map : nullptr, c);
  const cv::Scalar blue(220, 90, 0), green(0, 160, 0), scan_col(0, 140, 255);
  polyline(img, c, m.path, blue, 2);
  if (!m.path.empty()) {
    const Pose2& X = m.path.back();
    if (m.scan) {
      for (const Vec2& p : sensors::scan_points(bus::from_lcm(*m.scan), m.world.lidar.X_RL))
        cv::circle(img, c.px(X.transform(p)), 2, scan_col, cv::FILLED);
    }
    cv::circle(img, c.px({X.x, X.y}), static_cast<int>(m.world.robot.radius_m * c.scale), blue, 2, cv::LINE_AA);
    cv::line(img, c.px({X.x, X.y}),
             c.px({X.x + 0.3 * std::cos(X.yaw), X.y + 0.3 * std::sin(X.yaw)}), blue, 2, cv::LINE_AA);
  }
  cv::circle(img, c.px(m.world.goal.position), static_cast<int>(m.world.goal.tolerance_m * c.scale), green,
             2, cv::LINE_AA);
  char buf[128];
  std::snprintf(buf, sizeof buf, "step %d  t %.1f s  mode %s", step, t_s, m.mode.c_str());
  cv::rectangle(img, {2, 2}, {360, 24}, cv::Scalar(255, 255, 255), cv::FILLED);
  cv::putText(img, buf, {8, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  m.frame = img;
  cv::imshow("activeslam", img);
  cv::waitKey(1);
}

void LiveView::save_snapshot() const {
  if (!impl_->snapshot.empty() && !impl_->frame.empty() && !cv::imwrite(impl_->snapshot, impl_->frame))
    throw std::runtime_error("cannot write " + impl_->snapshot);
}

}  // namespace activeslam::report
