#pragma once
// activeslam_run --view: a live window (OpenCV highgui) with the map as it grows, the scan,
// the robot and its estimated path, the goal and the planner's current mode. It listens on the
// run's bus like any other component.

#include <memory>
#include <string>

#include "activeslam/bus/bus.hpp"
#include "activeslam/sim/world_spec.hpp"

namespace activeslam::report {

/// Opens and closes a test window; false (or an abort from Qt) when there is no display.
bool can_open_window();

class LiveView {
 public:
  /// Opens the window; OpenCV throws (cv::Exception) when there is no display.
  /// `snapshot`: where save_snapshot() writes the last frame ("" = nowhere).
  LiveView(bus::Bus& bus, const sim::WorldSpec& world, const std::string& snapshot = "");
  ~LiveView();
  /// Draws the current state; call once per control step.
  void draw(int step, double t_s);
  void save_snapshot() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace activeslam::report
