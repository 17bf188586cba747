// Benchmarks (not run as tests). BM_LidarScan/<beams>: one scan; BM_SimStep/<beams>: one
// control step on four_static (physics, people, odometry and a scan).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <limits>

#include "activeslam/nav/dwa.hpp"
#include "activeslam/nav/planner.hpp"
#include "activeslam/node/episode.hpp"
#include "activeslam/policy/observation.hpp"
#include "activeslam/policy/q_policy.hpp"
#include "activeslam/sensors/depth_net.hpp"
#include "activeslam/slam/rbpf_slam.hpp"
#include "activeslam/sim/simulator.hpp"
#include "activeslam/sim/world_io.hpp"
#include "policy/reference_observation.hpp"

using namespace activeslam;

namespace {

sim::WorldSpec four_static(int beams) {
  sim::WorldSpec w = sim::load_world_file(ACTIVESLAM_WORLDS_DIR "/four_static.yaml");
  w.lidar.beams = beams;
  w.max_steps = 1 << 30;
  return w;
}

void BM_LidarScan(benchmark::State& state) {
  const sim::WorldSpec w = four_static(static_cast<int>(state.range(0)));
  sim::Simulator sim(w, 1);
  const sensors::Lidar lidar(w.lidar);
  Rng rng(1);
  sensors::LaserScan scan;
  for (auto _ : state) {
    lidar.scan_into(w.robot.start, sim, rng, 0, scan);
    benchmark::DoNotOptimize(scan.ranges_m.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_LidarScan)->Arg(90)->Arg(180)->Arg(360)->Arg(720);

void BM_SimStep(benchmark::State& state) {
  const sim::WorldSpec w = four_static(static_cast<int>(state.range(0)));
  sim::Simulator sim(w, 1);
  int k = 0;
  for (auto _ : state) {
    // A slow weave that stays clear of the obstacles for long stretches.
    const auto& r = sim.step({0.2, 0.6 * std::sin(0.05 * k++)});
    if (r.done()) {
      state.PauseTiming();
      sim.reset(static_cast<std::uint64_t>(k));
      state.ResumeTiming();
    }
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimStep)->Arg(90)->Arg(180)->Arg(360)->Arg(720);

// A whole episode (four_static, seed 1: 500 steps) with the goal seeker: components called
// directly vs. the same components over the in-process LCM bus in lock-step.
void BM_EpisodeDirect(benchmark::State& state) {
  const sim::WorldSpec w = sim::load_world_file(ACTIVESLAM_WORLDS_DIR "/four_static.yaml");
  int steps = 0;
  for (auto _ : state) steps += node::run_direct_episode(w, 1, slam::EstimatorKind::kDeadReckoning).steps;
  state.counters["steps_per_s"] = benchmark::Counter(steps, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EpisodeDirect)->Unit(benchmark::kMillisecond);

void BM_EpisodeLockstepBus(benchmark::State& state) {
  const sim::WorldSpec w = sim::load_world_file(ACTIVESLAM_WORLDS_DIR "/four_static.yaml");
  node::LockstepOptions o;
  o.nav = node::nav_params_for(w);
  o.nav->estimator = slam::EstimatorKind::kDeadReckoning;
  int steps = 0;
  for (auto _ : state) steps += node::run_lockstep_episode(w, 1, o).steps;
  state.counters["steps_per_s"] = benchmark::Counter(steps, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EpisodeLockstepBus)->Unit(benchmark::kMillisecond);

// One particle-filter update (optimal proposal, 360-beam scan) with N particles: the filter is
// told to update on every call; the simulator's step between calls is not timed.
void BM_SlamUpdate(benchmark::State& state) {
  const sim::WorldSpec w = four_static(360);
  sim::Simulator sim(w, 1);
  slam::RbpfParams p;
  p.particles = static_cast<int>(state.range(0));
  p.localize_lin_m = 1e-3;
  p.localize_ang_rad = 1e-3;
  slam::RbpfSlam slam(p, 1);
  slam.initialize(w.robot.start);
  for (auto _ : state) {
    state.PauseTiming();
    // A circle of 0.2 m radius near the start: clear of everything, so it runs forever.
    sim.step({0.1, 0.5});
    state.ResumeTiming();
    slam.update(sim.scan(), sim.odometry());
  }
  if (sim.last_result().done()) state.SkipWithError("the robot hit something");
  // Seconds per particle (an inverted rate); the console shows it in its own unit.
  state.counters["s_per_particle"] = benchmark::Counter(
      static_cast<double>(state.range(0)), benchmark::Counter::kIsIterationInvariantRate |
                                               benchmark::Counter::kInvert);
}
BENCHMARK(BM_SlamUpdate)->Arg(10)->Arg(30)->Arg(100)->Unit(benchmark::kMillisecond);

// The full stack in one process at dt 0.2 s: simulator, FastSLAM with 30 particles and the
// planner, over the in-process LCM bus (four_static, seed 1, to the goal).
void BM_FullStackRbpf30(benchmark::State& state) {
  const sim::WorldSpec w = sim::load_world_file(ACTIVESLAM_WORLDS_DIR "/four_static.yaml");
  double sim_s = 0;
  for (auto _ : state) sim_s += node::run_lockstep_episode(w, 1).sim_time_s;
  state.counters["real_time_factor"] = benchmark::Counter(sim_s, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FullStackRbpf30)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

// One decision of the shipped goal-directed D3QN through OpenCV DNN: the observation from a
// real scan (sectors, stack, goal) and the forward pass. BM_PolicyForward/0 is the forward
// pass alone. /1 is a decision of a robot standing still, the worst case: every frame is seen
// from the pose it was taken at, so a fifth of its points (1-degree beams, 5-degree sectors)
// lie on sector edges, where std::atan2 decides. /2 is a decision in motion, as in a run: the
// robot drives four_static with the policy's own actions (the simulator's step between
// decisions is not timed; at the goal the episode starts again), so only the newest frame's
// points lie on edges. /2 times each decision with the steady clock (manual time): pausing the
// benchmark's timer reads the CPU-time clock, a system call of about 1 us on the VMs here.
void BM_PolicyForward(benchmark::State& state) {
  const sim::WorldSpec w = four_static(360);
  sim::Simulator sim(w, 1);
  policy::QPolicy q(ACTIVESLAM_MODELS_DIR "/d3qn_goal.onnx");
  policy::ObservationBuilder b(q.card().observation);
  const int mode = static_cast<int>(state.range(0));
  std::vector<float> obs = b.push(sim.scan(), w.lidar.X_RL, w.robot.start, w.goal.position);
  int episodes = 0;
  for (auto _ : state) {
    // Only /2 reads the clock: /0 and /1 are timed by the benchmark's own loop.
    const auto t0 = mode == 2 ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
    if (mode == 1) obs = b.push(sim.scan(), w.lidar.X_RL, w.robot.start, w.goal.position);
    if (mode == 2)
      obs = b.push(sim.scan(), w.lidar.X_RL, sim.ground_truth().X_WR, w.goal.position);
    const int a = q.act(obs);
    benchmark::DoNotOptimize(a);
    if (mode == 2) {
      state.SetIterationTime(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      const policy::Action& u = q.card().action(a);
      if (sim.step({u.v_mps, u.omega_radps}).done()) {
        if (sim.last_result().outcome != sim::Outcome::kGoal) {
          state.SkipWithError("the policy did not reach the goal");
          break;
        }
        sim.reset(1);
        b.reset();
        ++episodes;
      }
    }
  }
  state.SetItemsProcessed(state.iterations());
  if (mode == 2) state.counters["episodes"] = episodes;
}
BENCHMARK(BM_PolicyForward)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PolicyForward)->Arg(2)->UseManualTime()->Unit(benchmark::kMicrosecond);

// One decision of the shipped paper-reward D3QN (d3qn_paper: no goal inputs, one network),
// the observation and the forward pass, as BM_PolicyForward/1 for d3qn_goal.
void BM_PaperPolicyForward(benchmark::State& state) {
  const sim::WorldSpec w = four_static(360);
  sim::Simulator sim(w, 1);
  policy::QPolicy q(ACTIVESLAM_MODELS_DIR "/d3qn_paper.onnx");
  policy::ObservationBuilder b(q.card().observation);
  for (auto _ : state)
    benchmark::DoNotOptimize(q.act(b.push(sim.scan(), w.lidar.X_RL, w.robot.start, w.goal.position)));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PaperPolicyForward)->Unit(benchmark::kMicrosecond);

// The shipped goal network's observation alone (5 motion-compensated frames of 72 sectors
// from a 360-beam scan, the robot turning on the spot so every frame is re-pooled):
// BM_ObservationPush/1 is ObservationBuilder, /0 the reference per-point atan2 and hypot
// (tests/policy/reference_observation.hpp), the baseline.
void BM_ObservationPush(benchmark::State& state) {
  const sim::WorldSpec w = four_static(360);
  sim::Simulator sim(w, 1);
  const policy::ObservationParams p = policy::QPolicy(ACTIVESLAM_MODELS_DIR "/d3qn_goal.onnx").card().observation;
  policy::ObservationBuilder b(p);
  policy::reference::MotionCompensatedObservation ref(p);
  const bool builder = state.range(0) != 0;
  Pose2 X_WR = w.robot.start;
  for (auto _ : state) {
    X_WR.yaw = wrap_angle(X_WR.yaw + 0.01);
    if (builder)
      benchmark::DoNotOptimize(b.push(sim.scan(), w.lidar.X_RL, X_WR, w.goal.position, &X_WR).data());
    else
      benchmark::DoNotOptimize(ref.push(sim.scan(), w.lidar.X_RL, X_WR, w.goal.position, &X_WR).data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ObservationPush)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// One camera frame (RGB and true depth, 160x128) on four_static from the start pose;
// BM_CameraFrame/1 adds the pseudo-scan from its depth.
void BM_CameraFrame(benchmark::State& state) {
  const sim::WorldSpec w = four_static(360);
  sim::Simulator sim(w, 1);
  const sensors::Camera camera{sensors::CameraParams{}};
  Rng rng(1);
  sensors::CameraFrame frame;
  for (auto _ : state) {
    camera.render(w.robot.start, sim, rng, 0, frame);
    if (state.range(0) != 0) benchmark::DoNotOptimize(sensors::pseudo_scan(camera, frame.depth_m));
    benchmark::DoNotOptimize(frame.rgb.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CameraFrame)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The shipped FCRN through OpenCV DNN on one rendered frame: the forward pass and the
// resize to the camera's resolution (BM_DepthForward/0); /1 adds the pseudo-scan, i.e.
// everything camera mode does per step before the policy.
void BM_DepthForward(benchmark::State& state) {
  const sim::WorldSpec w = four_static(360);
  sim::Simulator sim(w, 1);
  const sensors::Camera camera{sensors::CameraParams{}};
  sensors::DepthNet net(ACTIVESLAM_MODELS_DIR "/fcrn_depth.onnx");
  Rng rng(1);
  sensors::CameraFrame frame;
  camera.render(w.robot.start, sim, rng, 0, frame);
  std::vector<float> depth;
  for (auto _ : state) {
    net.predict(frame, depth);
    if (state.range(0) != 0) benchmark::DoNotOptimize(sensors::pseudo_scan(camera, depth));
    benchmark::DoNotOptimize(depth.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_DepthForward)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The classical planner's DWA on four_static's scan from the start (returns within 3 m, as
// the planner takes them): the nearest-point distance at every step of every arc it rolls out,
// by one running minimum of the squared distances (/0, the plain loop) and by
// nav::nearest_distance_m's four (/1), which give the same bits; and one whole decision with a
// person walking at the robot.
std::vector<Vec2> start_scan_points() {
  const sim::WorldSpec w = four_static(360);
  sim::Simulator sim(w, 1);
  const sensors::Lidar lidar(w.lidar);
  Rng rng(1);
  sensors::LaserScan scan;
  lidar.scan_into(w.robot.start, sim, rng, 0, scan);
  return sensors::scan_points(scan, Pose2{}, 3.0);
}

std::vector<Vec2> arc_points(const nav::DwaParams& p) {
  std::vector<Vec2> q;
  const int steps = static_cast<int>(std::lround(p.horizon_s / p.sim_dt_s));
  for (int iv = 0; iv <= p.speed_samples; ++iv)
    for (int iw = 0; iw < p.yaw_rate_samples; ++iw) {
      const double v = p.max_speed_mps * iv / p.speed_samples;
      const double w = -p.max_yaw_rate_radps + 2 * p.max_yaw_rate_radps * iw / (p.yaw_rate_samples - 1);
      double x = 0, y = 0, th = 0;
      for (int k = 0; k < steps; ++k) {
        x += v * p.sim_dt_s * std::cos(th + 0.5 * w * p.sim_dt_s);
        y += v * p.sim_dt_s * std::sin(th + 0.5 * w * p.sim_dt_s);
        th += w * p.sim_dt_s;
        q.push_back({x, y});
      }
    }
  return q;
}

double one_minimum(const std::vector<Vec2>& pts, double x, double y) {
  double min_sq = std::numeric_limits<double>::infinity();
  for (const auto& o : pts) min_sq = std::min(min_sq, (o.x - x) * (o.x - x) + (o.y - y) * (o.y - y));
  if (!(min_sq < std::numeric_limits<double>::infinity())) return min_sq;
  double nearest = std::numeric_limits<double>::infinity();
  for (const auto& o : pts)
    if ((o.x - x) * (o.x - x) + (o.y - y) * (o.y - y) <= min_sq * (1 + 1e-9))
      nearest = std::min(nearest, std::hypot(o.x - x, o.y - y));
  return nearest;
}

void BM_NearestDistance(benchmark::State& state) {
  const std::vector<Vec2> pts = start_scan_points();
  const std::vector<Vec2> queries = arc_points(nav::ClassicalParams{}.dwa);
  for (auto _ : state) {
    double sum = 0;
    if (state.range(0) == 0) {
      for (const auto& q : queries) sum += one_minimum(pts, q.x, q.y);
    } else {
      for (const auto& q : queries) sum += nav::nearest_distance_m(pts, q.x, q.y);
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(queries.size()));
  state.counters["points"] = static_cast<double>(pts.size());
}
BENCHMARK(BM_NearestDistance)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_DwaCommand(benchmark::State& state) {
  const std::vector<Vec2> pts = start_scan_points();
  const nav::DwaParams p = nav::ClassicalParams{}.dwa;
  nav::MovingObstacles moving;  // a person 2.5 m ahead walking at the robot at 0.5 m/s
  for (int k = 1; k <= 30; ++k) {
    moving.points_R.emplace_back();
    for (int i = 0; i < 8; ++i)
      moving.points_R.back().push_back({2.5 - 0.05 * k + 0.2 * std::cos(i * 0.785), 0.2 * std::sin(i * 0.785)});
  }
  for (auto _ : state) benchmark::DoNotOptimize(nav::dwa_command(pts, {3.0, 0.5}, p, moving));
}
BENCHMARK(BM_DwaCommand)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
