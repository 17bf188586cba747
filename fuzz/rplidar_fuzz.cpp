// The RPLIDAR's response stream: what activeslam_rplidar does with the bytes of its serial
// port (ResponseParser::feed, in pieces of any size) and with the scan nodes that come out
// (ScanAssembler::add). Nothing may crash, and a revolution must be one the driver can
// publish: one range per node slot, each a distance in the sensor's reach or a REP-117
// non-return, at finite angles.

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "activeslam/drivers/rplidar_protocol.hpp"
#include "activeslam/drivers/scan_assembler.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace activeslam::drivers;
  if (size == 0) return 0;
  const size_t piece = 1 + data[0] % 64;
  rplidar::ResponseParser parser;
  ScanAssembler assembler;
  std::vector<rplidar::Response> out;
  std::int64_t utime = 0;
  for (size_t at = 1; at < size; at += piece) {
    const size_t n = at + piece <= size ? piece : size - at;
    out.clear();
    parser.feed(data + at, n, out);
    for (const auto& r : out) {
      if (r.kind != rplidar::Response::Kind::kNode) continue;
      utime += 500;  // a node every 0.5 ms, as at 2,000 samples a second
      const auto rev = assembler.add(r.node, utime);
      if (!rev) continue;
      if (rev->ranges_m.empty() || !std::isfinite(rev->angle_min_rad) ||
          !std::isfinite(rev->angle_increment_rad) || rev->angle_increment_rad <= 0.0)
        std::abort();
      for (float x : rev->ranges_m)
        if (!(std::isinf(x) || std::isnan(x) || (x >= 0.0f && x < 70.0f))) std::abort();
    }
  }
  return 0;
}
