#pragma once
// The LCM channels of activeslam, in one place (docs/lcm.md describes each).

#include <string>

namespace activeslam::bus::channel {

constexpr const char* kScan = "SCAN";                  // laser_scan_t, robot -> SLAM, planner
constexpr const char* kOdom = "ODOM";                  // odometry_t, robot -> SLAM, planner
constexpr const char* kCmdVel = "CMD_VEL";             // velocity_command_t, planner -> robot
constexpr const char* kPose = "POSE";                  // pose_estimate_t, estimator -> planner
constexpr const char* kInitialPose = "INITIAL_POSE";   // pose_estimate_t, where the robot starts
constexpr const char* kMap = "MAP";                    // occupancy_grid_t, SLAM -> planner
constexpr const char* kGoal = "GOAL";                  // goal_t, user or simulator -> planner
constexpr const char* kGroundTruth = "GROUND_TRUTH";   // ground_truth_t, simulator -> evaluation
constexpr const char* kPolicy = "POLICY";              // policy_decision_t, planner -> monitoring
constexpr const char* kEvent = "EVENT";                // episode_event_t, simulator -> everyone
constexpr const char* kCamera = "CAMERA";              // camera_image_t, robot -> planner (camera mode)

/// The channel names one program uses: the defaults above, renamed in activeslam_robot's
/// config when a robot's drivers use others.
struct Names {
  std::string scan = kScan;
  std::string odom = kOdom;
  std::string cmd_vel = kCmdVel;
  std::string pose = kPose;
  std::string initial_pose = kInitialPose;
  std::string map = kMap;
  std::string goal = kGoal;
  std::string policy = kPolicy;
  std::string event = kEvent;
  std::string camera = kCamera;
};

}  // namespace activeslam::bus::channel
