#include "activeslam/app/outputs.hpp"

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <stdexcept>

namespace activeslam::app {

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

}  // namespace activeslam::app
