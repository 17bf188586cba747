#pragma once
// Where the planner's view of obstacles comes from.

#include <string>

#include "activeslam/common/enum_names.hpp"

namespace activeslam::sensors {

enum class SensorKind {
  kLidar,   ///< the 2D lidar's scan
  kCamera,  ///< the pseudo-scan of the depth predicted from the camera's RGB
};

inline constexpr common::EnumNames<SensorKind, 2> kSensorKindNames{{{SensorKind::kLidar, "lidar"},
                                                                    {SensorKind::kCamera, "camera"}}};
inline const char* to_string(SensorKind k) { return common::enum_name(kSensorKindNames, k); }
/// Throws std::invalid_argument for an unknown name.
inline SensorKind parse_sensor_kind(const std::string& s) { return common::parse_enum(kSensorKindNames, s, "sensor"); }

}  // namespace activeslam::sensors
