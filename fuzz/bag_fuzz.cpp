// ROS bags: what activeslam_rawlog --bag does with a file (interop::read_bag: a ROS 1 bag, an
// MCAP file or a rosbag2 sqlite3 database, told apart by their first bytes), then the decoding
// of every message of the types the importer reads. A bad file or message must be refused with
// a std::runtime_error naming the file; anything else is a finding.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "activeslam/interop/bag.hpp"
#include "activeslam/interop/ros_msgs.hpp"
#include "fuzz_common.hpp"

namespace {

template <class T>
void decode_all(const activeslam::interop::Bag& bag, activeslam::interop::RosType t) {
  for (std::size_t k = 0; k < bag.messages.size(); ++k) {
    const auto& m = bag.messages[k];
    if (!activeslam::interop::is_type(bag.topics[m.topic].type, t)) continue;
    try {
      (void)activeslam::interop::decode_message<T>(bag, m, k);
    } catch (const std::runtime_error&) {
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace activeslam::interop;
  const std::string path = activeslam::fuzz::write_scratch("input.bag", data, size);
  Bag bag;
  try {
    bag = read_bag(path);
  } catch (const std::runtime_error& e) {
    static const bool verbose = std::getenv("ACTIVESLAM_FUZZ_VERBOSE") != nullptr;
    if (verbose) std::fprintf(stderr, "  refused: %s\n", e.what());
    return 0;
  }
  for (const auto& m : bag.messages)
    if (m.topic >= bag.topics.size()) std::abort();
  decode_all<LaserScan>(bag, RosType::kLaserScan);
  decode_all<Odometry>(bag, RosType::kOdometry);
  decode_all<PoseWithCovarianceStamped>(bag, RosType::kPoseWithCovarianceStamped);
  decode_all<TFMessage>(bag, RosType::kTFMessage);
  return 0;
}
