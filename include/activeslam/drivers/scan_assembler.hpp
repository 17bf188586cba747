#pragma once
// RPLIDAR measurement nodes to whole revolutions in the LCM contract's form: beams at fixed
// angles counter-clockwise from -pi (REP-103), REP-117 values (+inf no return, -inf closer
// than range_min_m, NaN a beam no node fell on). The RPLIDAR measures clockwise seen from
// above; mounted upside down it measures counter-clockwise (`clockwise: false`).

#include <cstdint>
#include <optional>
#include <vector>

#include "activeslam/drivers/rplidar_protocol.hpp"

namespace activeslam::drivers {

struct ScanParams {
  int beams = 360;              ///< beams per revolution
  double range_min_m = 0.15;    ///< the A2's
  double range_max_m = 12.0;
  bool clockwise = true;        ///< the device's angles run clockwise in the laser frame
  int min_nodes = 100;          ///< fewer in a revolution: a partial one, dropped
  double max_step_deg = 30.0;   ///< a node further on than this from the last one is taken
                                ///< for garbage that passed the check bits, and dropped
};

/// One revolution.
struct Revolution {
  std::int64_t utime = 0;       ///< µs (wall clock): when its first node arrived
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
  double scan_time_s = 0.0;     ///< from this revolution's start to the next one's
  int nodes = 0;
  std::vector<float> ranges_m;
};

struct AssemblerStats {
  std::uint64_t revolutions = 0;
  std::uint64_t partial_dropped = 0;  ///< revolutions with fewer than min_nodes
  std::uint64_t nodes = 0;
  std::uint64_t implausible = 0;      ///< nodes dropped for an angle out of sequence
  std::uint64_t stray_starts = 0;     ///< start flags ignored: the angle had not come round
};

class ScanAssembler {
 public:
  explicit ScanAssembler(const ScanParams& params = {});
  /// A node that arrived at `utime`; returns the revolution it completes. The device sweeps
  /// its angle forward in small steps, so a revolution ends where the angle comes round past
  /// 0 (with the start flag, or without it when that node was lost); a start flag elsewhere
  /// and a node that jumps ahead by more than max_step_deg are garbage that happened to pass
  /// the check bits (dropped, counted), unless three in a row agree (the scan restarted).
  std::optional<Revolution> add(const rplidar::Node& node, std::int64_t utime);
  /// Drops the revolution in progress (the scan was restarted).
  void reset();
  const AssemblerStats& stats() const { return stats_; }
  const ScanParams& params() const { return params_; }

 private:
  void begin(std::int64_t utime);
  ScanParams params_;
  Revolution cur_;
  bool open_ = false;
  double last_angle_deg_ = -1.0;
  int rejected_in_row_ = 0;
  AssemblerStats stats_;
};

}  // namespace activeslam::drivers
