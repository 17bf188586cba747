#include "activeslam/node/episode.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "activeslam/report/map_quality.hpp"
#include "activeslam/report/metrics.hpp"
#include "activeslam/node/sim_node.hpp"
#include "activeslam/bus/log.hpp"
#include "activeslam/common/hash.hpp"
#include "activeslam/bus/channels.hpp"
#include "activeslam/nav/planner.hpp"
#include "activeslam/slam/dead_reckoning.hpp"

namespace activeslam::node {

NavParams nav_params_for(const sim::WorldSpec& world, NavParams p) {
  p.planner.robot_radius_m = world.robot.radius_m;
  p.planner.max_speed_mps = world.robot.max_speed_mps;
  p.planner.max_yaw_rate_radps = world.robot.max_yaw_rate_radps;
  p.odometry_noise = world.odometry;
  p.X_RL = world.lidar.X_RL;
  p.slam.max_insert_distance_m = world.lidar.range_max_m;
  p.planner.explore.explorer.sensor_range_m = world.lidar.range_max_m;
  return p;
}

namespace {

// Measures an episode from the simulator's side (ground truth is fine here: evaluation).
class Recorder {
 public:
  Recorder(const sim::Simulator& sim, std::uint64_t seed)
      : sim_(sim), t0_(std::chrono::steady_clock::now()) {
    rec_.world = sim.world().name;
    rec_.seed = seed;
    rec_.min_clearance_m = sim.clearance_m();
    rec_.trajectory_hash = hash_step(fnv1a(&seed, sizeof seed));
    record();
  }

  // Call after each step; `before` is the true pose before it, `cmd` what drove it.
  void stepped(const Pose2& before, const sim::VelocityCommand& cmd, const StepObserver& observer) {
    rec_.commands.push_back(cmd);
    const Pose2& after = sim_.ground_truth().X_WR;
    rec_.path_length_m += std::hypot(after.x - before.x, after.y - before.y);
    rec_.min_clearance_m = std::min(rec_.min_clearance_m, sim_.clearance_m());
    rec_.trajectory_hash = hash_step(rec_.trajectory_hash);
    record();
    rec_.steps = sim_.last_result().step;
    if (observer) observer(sim_, rec_);
  }

  void decided(int action, const std::string& mode) {
    rec_.actions.push_back(action);
    rec_.modes.push_back(mode);
    if (rec_.mode.find(mode) == std::string::npos) rec_.mode += (rec_.mode.empty() ? "" : "+") + mode;
  }
  void decided(const nav::Decision& d) { decided(d.action, d.mode); }

  EpisodeRecord finish() {
    const auto& res = sim_.last_result();
    rec_.outcome = res.outcome;
    rec_.collided_with = res.collided_with;
    rec_.steps = res.step;
    rec_.sim_time_s = res.t_s;
    const Pose2& last = rec_.X_WR_true.back();
    rec_.final_goal_distance_m = distance({last.x, last.y}, sim_.world().goal.position);
    rec_.odom_final_error_m =
        std::hypot(rec_.X_WR_odom.back().x - last.x, rec_.X_WR_odom.back().y - last.y);
    rec_.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    return rec_;
  }

 private:
  std::uint64_t hash_step(std::uint64_t h) const {
    const auto& gt = sim_.ground_truth();
    const double truth[3] = {gt.X_WR.x, gt.X_WR.y, gt.X_WR.yaw};
    h = fnv1a(truth, sizeof truth, h);
    const auto& o = sim_.odometry().X_OR;
    const double odom[3] = {o.x, o.y, o.yaw};
    h = fnv1a(odom, sizeof odom, h);
    const auto& r = sim_.scan().ranges_m;
    return fnv1a(r.data(), r.size() * sizeof(float), h);
  }
  void record() {
    rec_.utime.push_back(sim_.ground_truth().utime);
    rec_.X_WR_true.push_back(sim_.ground_truth().X_WR);
    rec_.X_WR_odom.push_back(sim_.world().robot.start * sim_.odometry().X_OR);
  }

  const sim::Simulator& sim_;
  std::chrono::steady_clock::time_point t0_;
  EpisodeRecord rec_;
};

}  // namespace

namespace {

// Fills the estimation side of a record: estimates are at the utimes of steps 0..n-1.
void add_estimates(EpisodeRecord& rec, const std::vector<slam::PoseEstimate>& est,
                   const slam::PoseEstimator& estimator) {
  rec.estimator = slam::to_string(estimator.kind());
  for (const auto& e : est) {
    rec.est_utime.push_back(e.utime);
    rec.X_WR_est.push_back(e.X_MR);
  }
  std::vector<Pose2> truth(rec.X_WR_true.begin(),
                           rec.X_WR_true.begin() + std::min(rec.X_WR_true.size(), est.size()));
  std::vector<Pose2> odom(rec.X_WR_odom.begin(),
                          rec.X_WR_odom.begin() + std::min(rec.X_WR_odom.size(), est.size()));
  rec.ate_online_rmse_m = report::position_rmse_m(rec.X_WR_est, truth);
  if (!rec.X_WR_est.empty() && truth.size() == rec.X_WR_est.size())
    rec.final_pose_error_m = std::hypot(rec.X_WR_est.back().x - truth.back().x,
                                        rec.X_WR_est.back().y - truth.back().y);
  rec.odom_ate_rmse_m = report::position_rmse_m(odom, truth);
  if (const auto* rbpf = dynamic_cast<const slam::RbpfSlam*>(&estimator)) {
    for (const auto& [t, p] : rbpf->most_likely_trajectory()) rec.X_WR_slam.push_back(p);
    rec.ate_rmse_m = report::position_rmse_m(rec.X_WR_slam, truth);
    rec.slam_update_ms_median = report::median(rbpf->stats().update_ms);
    rec.slam_divergences = rbpf->stats().divergences;
    rec.slam_gated_particles = rbpf->stats().gated_particles;
  } else {
    rec.X_WR_slam = rec.X_WR_est;
    rec.ate_rmse_m = rec.ate_online_rmse_m;
  }
  rec.map = estimator.map();
}

void add_planner(EpisodeRecord& rec, const nav::Planner& planner) {
  if (!planner.forward_us().empty()) rec.policy_forward_us_median = report::median(planner.forward_us());
}

}  // namespace

ExploreSummary summarize_exploration(const EpisodeRecord& rec) {
  ExploreSummary s;
  s.reachable_m2 = rec.reachable_area_m2;
  if (rec.coverage.empty()) return s;
  s.coverage = rec.coverage.back().coverage;
  s.explored_m2 = rec.coverage.back().explored_m2;
  for (const auto& c : rec.coverage) {
    if (s.time_to_90_coverage_s < 0 && c.coverage >= 0.90) s.time_to_90_coverage_s = c.t_s;
    if (s.time_to_95_coverage_s < 0 && c.coverage >= 0.95) s.time_to_95_coverage_s = c.t_s;
  }
  if (s.time_to_95_coverage_s >= 0) {
    const std::int64_t until = rec.utime.front() + static_cast<std::int64_t>(std::llround(s.time_to_95_coverage_s * 1e6));
    s.path_to_95_coverage_m = 0.0;
    for (size_t k = 1; k < rec.X_WR_true.size() && rec.utime[k] <= until; ++k)
      s.path_to_95_coverage_m += std::hypot(rec.X_WR_true[k].x - rec.X_WR_true[k - 1].x,
                                            rec.X_WR_true[k].y - rec.X_WR_true[k - 1].y);
  }
  return s;
}

EpisodeRecord run_direct_episode(const sim::WorldSpec& world, std::uint64_t seed,
                                 slam::EstimatorKind estimator, const StepObserver& observer,
                                 nav::PlannerMode mode) {
  sim::Simulator sim(world, seed);
  NavParams params = nav_params_for(world);
  params.estimator = estimator;
  params.seed = seed;
  params.planner.mode = mode;
  const auto planner = nav::make_planner(params.planner);
  const auto est_ptr = make_estimator(params);
  est_ptr->initialize(world.robot.start);
  // As SlamNode does it: the scans without what may walk, the tracker on the map as MAP
  // would carry it (map_rate_hz of sensor time).
  const bool without_movers = params.slam_without_movers && estimator == slam::EstimatorKind::kRbpf;
  MoverFilter movers(params.X_RL);
  movers.restart(world.robot.start);
  std::vector<slam::PoseEstimate> estimates;
  Recorder rec(sim, seed);
  while (!sim.last_result().done()) {
    const sensors::OdometryReading& odom = sim.odometry();
    const slam::PoseEstimate est =
        est_ptr->update(without_movers ? movers.filter(sim.scan(), odom) : sim.scan(), odom);
    movers.estimated(est.X_MR, odom);
    if (without_movers) movers.refresh_map(*est_ptr, odom.utime, params.map_rate_hz);
    estimates.push_back(est);
    const nav::Decision d =
        planner->decide({sim.scan(), params.X_RL, est.X_MR, world.goal.position});
    const nav::Twist& t = d.twist;
    rec.decided(d);
    const Pose2 before = sim.ground_truth().X_WR;
    const sim::VelocityCommand cmd{t.v_mps, t.omega_radps};
    sim.step(cmd);
    rec.stepped(before, cmd, observer);
  }
  EpisodeRecord out = rec.finish();
  add_estimates(out, estimates, *est_ptr);
  add_planner(out, *planner);
  return out;
}

EpisodeRecord run_lockstep_episode(const sim::WorldSpec& world, std::uint64_t seed,
                                   const LockstepOptions& options) {
  bus::Bus bus(bus::kInProcessUrl);
  SimNode sim_node(bus, world, seed);
  // The logger subscribes first, so it sees every message before any component reacts.
  std::unique_ptr<bus::LogWriter> log;
  if (!options.log_path.empty())
    log = std::make_unique<bus::LogWriter>(bus, options.log_path,
                                           [&sim_node] { return sim_node.utime(); });
  std::unique_ptr<bus::Bus> mirror;
  if (!options.mirror_url.empty()) {
    mirror = std::make_unique<bus::Bus>(options.mirror_url);
    bus.subscribe_raw(".*", [&mirror](const bus::RawMessage& m) {
      mirror->publish_raw(m.channel, m.data, m.size);
    });
  }
  NavParams nav = options.nav ? *options.nav : nav_params_for(world);
  if (!options.nav) nav.seed = seed;
  if (nav.planner.sensor == sensors::SensorKind::kCamera) sim_node.enable_camera(sensors::CameraParams{});
  NavNode nav_node(bus, nav);
  const bool explore = nav.planner.mode == nav::PlannerMode::kExplore;
  if (explore) sim_node.simulator().set_goal_ends_episode(false);
  const sim::Simulator& sim = sim_node.simulator();
  if (options.on_bus) options.on_bus(bus);
  Recorder rec(sim, seed);
  // Explore mode: how much of the reachable free area each map knows, as it grows.
  std::vector<EpisodeRecord::CoverageSample> coverage;
  report::ReachableArea area;
  if (explore) {
    area = report::reachable_free_area(world);
    bus.subscribe<activeslam::occupancy_grid_t>(nav.channels.map, [&](const activeslam::occupancy_grid_t& m) {
      const slam::OccupancyGrid grid = bus::from_lcm(m);
      EpisodeRecord::CoverageSample c;
      c.t_s = sim.last_result().t_s;
      c.coverage = report::coverage_of(grid, area);
      c.explored_m2 = c.coverage * area.area_m2();
      c.precision = report::evaluate_map(grid, world, {}).precision;
      coverage.push_back(c);
    });
  }
  const auto covered = [&] {
    return options.stop_at_coverage > 0 && !coverage.empty() &&
           coverage.back().coverage >= options.stop_at_coverage;
  };
  bus.subscribe<activeslam::policy_decision_t>(
      bus::channel::kPolicy,
      [&rec](const activeslam::policy_decision_t& p) { rec.decided(p.action, p.mode); });
  const auto wall0 = std::chrono::steady_clock::now();
  while (!sim.last_result().done() && !nav_node.planner().planner().finished() && !covered()) {
    if (options.realtime)
      std::this_thread::sleep_until(
          wall0 + std::chrono::duration<double>(sim.last_result().step * world.dt_s));
    sim_node.publish_observation();
    bus.handle_pending();
    if (!sim_node.has_answer())
      throw std::logic_error("lock-step: the planner did not answer step " +
                             std::to_string(sim.last_result().step) + " (bus: " +
                             std::to_string(bus.total_dropped()) + " messages dropped)");
    if (options.on_camera && sim_node.camera_frame())
      options.on_camera(sim.last_result().step, *sim_node.camera_frame(),
                        nav_node.planner().predicted_depth());
    const Pose2 before = sim.ground_truth().X_WR;
    sim_node.step();
    rec.stepped(before, sim_node.last_command(), options.observer);
  }
  bus.handle_pending();  // deliver the final EVENT (to the log, too)
  EpisodeRecord out = rec.finish();
  add_estimates(out, nav_node.estimates(), nav_node.estimator());
  add_planner(out, nav_node.planner().planner());
  if (explore) {
    out.explored = nav_node.planner().planner().finished();
    out.coverage = std::move(coverage);
    out.reachable_area_m2 = area.area_m2();
    if (const auto* e = dynamic_cast<const nav::ExplorePlanner*>(&nav_node.planner().planner())) {
      out.explore_choices = e->choices();
      out.explore_loop_closures = e->loop_closures();
    }
  }
  return out;
}

}  // namespace activeslam::node
