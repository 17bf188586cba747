#include "activeslam/app/episode.hpp"

#include <chrono>
#include <cmath>

#include "activeslam/nav/goal_seeker.hpp"

namespace activeslam::app {

std::uint64_t fnv1a(const void* data, std::size_t n, std::uint64_t h) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ULL;
  }
  return h;
}

namespace {
std::uint64_t hash_step(std::uint64_t h, const sim::Simulator& s) {
  const auto& gt = s.ground_truth();
  const double truth[3] = {gt.X_WR.x, gt.X_WR.y, gt.X_WR.yaw};
  h = fnv1a(truth, sizeof truth, h);
  const auto& o = s.odometry().X_OR;
  const double odom[3] = {o.x, o.y, o.yaw};
  h = fnv1a(odom, sizeof odom, h);
  const auto& r = s.scan().ranges_m;
  return fnv1a(r.data(), r.size() * sizeof(float), h);
}
}  // namespace

EpisodeRecord run_goal_seeker_episode(const sim::WorldSpec& world, std::uint64_t seed,
                                      const StepObserver& observer) {
  const auto t0 = std::chrono::steady_clock::now();
  sim::Simulator sim(world, seed);
  nav::GoalSeekerParams gp;
  gp.robot_radius_m = world.robot.radius_m;
  nav::GoalSeeker seeker(gp);
  const Pose2 X_WO = world.robot.start;  // the odom frame is where the robot started

  EpisodeRecord rec;
  rec.world = world.name;
  rec.seed = seed;
  rec.min_clearance_m = sim.clearance_m();
  rec.trajectory_hash = hash_step(fnv1a(&seed, sizeof seed), sim);
  auto record = [&] {
    rec.utime.push_back(sim.ground_truth().utime);
    rec.X_WR_true.push_back(sim.ground_truth().X_WR);
    rec.X_WR_odom.push_back(X_WO * sim.odometry().X_OR);
  };
  record();
  while (!sim.last_result().done()) {
    const Pose2 X_WR_est = X_WO * sim.odometry().X_OR;
    const nav::Twist t =
        seeker.command(X_WR_est, world.goal.position, sim.scan(), world.lidar.X_RL);
    const Pose2 before = sim.ground_truth().X_WR;
    sim.step({t.v_mps, t.omega_radps});
    const Pose2& after = sim.ground_truth().X_WR;
    rec.path_length_m += std::hypot(after.x - before.x, after.y - before.y);
    rec.min_clearance_m = std::min(rec.min_clearance_m, sim.clearance_m());
    rec.trajectory_hash = hash_step(rec.trajectory_hash, sim);
    record();
    rec.steps = sim.last_result().step;
    if (observer) observer(sim, rec);
  }
  const auto& res = sim.last_result();
  rec.outcome = res.outcome;
  rec.collided_with = res.collided_with;
  rec.steps = res.step;
  rec.sim_time_s = res.t_s;
  const Pose2& last = rec.X_WR_true.back();
  rec.final_goal_distance_m = distance({last.x, last.y}, world.goal.position);
  rec.odom_final_error_m =
      std::hypot(rec.X_WR_odom.back().x - last.x, rec.X_WR_odom.back().y - last.y);
  rec.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rec;
}

}  // namespace activeslam::app
