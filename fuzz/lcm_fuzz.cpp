// Every LCM message type through bus::decode_checked, the one decode every receiver uses:
// the first byte picks the type, the rest is the message. A message it accepts goes through
// the conversion its receiver applies.

#include <cstdint>
#include <string>

#include "activeslam/bus/messages.hpp"

using namespace activeslam;

namespace {

template <class T, class Use>
void decode(const std::uint8_t* data, size_t size, Use use) {
  T msg;
  if (bus::decode_checked(data, size, msg).empty()) use(msg);
}

template <class T>
void decode(const std::uint8_t* data, size_t size) {
  decode<T>(data, size, [](const T&) {});
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::uint8_t type = data[0];
  ++data;
  --size;
  switch (type % 10) {
    case 0: decode<laser_scan_t>(data, size, [](const laser_scan_t& m) { (void)bus::from_lcm(m); }); break;
    case 1: decode<odometry_t>(data, size, [](const odometry_t& m) { (void)bus::from_lcm(m); }); break;
    case 2: decode<velocity_command_t>(data, size); break;
    case 3: decode<pose_estimate_t>(data, size, [](const pose_estimate_t& m) { (void)bus::pose_of(m); }); break;
    case 4: decode<occupancy_grid_t>(data, size, [](const occupancy_grid_t& m) { (void)bus::from_lcm(m); }); break;
    case 5: decode<goal_t>(data, size); break;
    case 6: decode<ground_truth_t>(data, size); break;
    case 7: decode<policy_decision_t>(data, size); break;
    case 8: decode<episode_event_t>(data, size); break;
    case 9:
      decode<camera_image_t>(data, size, [](const camera_image_t& m) {
        (void)bus::from_lcm(m);
        (void)bus::camera_params_of(m);
      });
      break;
  }
  return 0;
}
