#pragma once
// What the navigation stack needs from a pose estimator, whatever it is: dead reckoning or
// the particle filter. Plain structs only.

#include <optional>
#include <string>

#include "activeslam/common/enum_names.hpp"
#include "activeslam/sensors/lidar.hpp"
#include "activeslam/sensors/odometry.hpp"
#include "activeslam/slam/dead_reckoning.hpp"
#include "activeslam/slam/occupancy_grid.hpp"

namespace activeslam::slam {

enum class EstimatorKind {
  kRbpf,           ///< FastSLAM (RbpfSlam)
  kDeadReckoning,  ///< odometry alone, the baseline
};

inline constexpr common::EnumNames<EstimatorKind, 2> kEstimatorKindNames{
    {{EstimatorKind::kRbpf, "rbpf"}, {EstimatorKind::kDeadReckoning, "dead_reckoning"}}};
inline const char* to_string(EstimatorKind k) { return common::enum_name(kEstimatorKindNames, k); }
/// Throws std::invalid_argument for an unknown name.
inline EstimatorKind parse_estimator_kind(const std::string& s) {
  return common::parse_enum(kEstimatorKindNames, s, "estimator");
}

class PoseEstimator {
 public:
  virtual ~PoseEstimator() = default;
  virtual EstimatorKind kind() const = 0;
  /// Where the robot is in the map when it starts.
  virtual void initialize(const Pose2& X_MR) = 0;
  virtual bool initialized() const = 0;
  /// One control step: the scan and the odometry taken at the same time.
  virtual PoseEstimate update(const sensors::LaserScan& scan,
                              const sensors::OdometryReading& odom) = 0;
  /// The map built so far, if the estimator builds one.
  virtual std::optional<OccupancyGrid> map() const { return std::nullopt; }
};

/// DeadReckoning behind the PoseEstimator interface (it ignores the scans).
class DeadReckoningEstimator : public PoseEstimator {
 public:
  explicit DeadReckoningEstimator(const sensors::OdometryParams& noise) : dr_(noise) {}
  EstimatorKind kind() const override { return EstimatorKind::kDeadReckoning; }
  void initialize(const Pose2& X_MR) override { dr_.initialize(X_MR); }
  bool initialized() const override { return dr_.initialized(); }
  PoseEstimate update(const sensors::LaserScan&, const sensors::OdometryReading& odom) override {
    return dr_.update(odom);
  }

 private:
  DeadReckoning dr_;
};

}  // namespace activeslam::slam
