// activeslam_robot_probe: a robot's drivers for activeslam_robot over LCM, scripted, that
// also watches what comes back. It publishes SCAN and ODOM (the odometry integrates the
// CMD_VEL it receives), a GOAL ahead, and the faults a scenario asks for; it timestamps every
// CMD_VEL and EVENT on its monotonic clock and writes what it measured as json.
//   timing:      clear way ahead, then an obstacle inside the stop distance, then silence:
//                CMD_VEL period jitter, time to the emergency stop, time to the stale stop.
//   clock_jumps: SCAN/ODOM utime an hour back, then an hour ahead, then right again.
//   garbage:     1000 undecodable messages a second on SCAN and ODOM beside the real ones.
//   scan_only:   SCAN and no ODOM.
// Used by tests/app/robot_faults_test.sh (outcomes) and tools/robot_deadlines.sh (figures).

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <random>

#include "activeslam/bus/bus.hpp"
#include "activeslam/bus/channels.hpp"
#include "activeslam/bus/messages.hpp"
#include "activeslam/common/pose2.hpp"

using namespace activeslam;

namespace {

std::int64_t steady_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
std::int64_t wall_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const double i = q * (v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(i));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (v[hi] - v[lo]) * (i - lo);
}

struct Cmd {
  std::int64_t t_us;  // monotonic, received
  double v_mps, omega_radps;
};

class Probe {
 public:
  Probe(const std::string& url, double rate_hz, std::uint64_t seed)
      : bus_(url), period_us_(static_cast<std::int64_t>(1e6 / rate_hz)), rng_(seed) {
    bus_.set_warning_sink([](const std::string&) {});
    // Stamped with LCM's own reception time (its receive thread's), on the monotonic clock,
    // so the probe's own scheduling does not show as the robot's jitter.
    bus_.subscribe_raw(ch_.cmd_vel, [this](const bus::RawMessage& m) {
      activeslam::velocity_command_t c{};
      if (c.decode(m.data, 0, static_cast<int>(m.size)) < 0) return;
      cmds_.push_back({m.recv_utime - wall_minus_steady_us_, c.v_mps, c.omega_radps});
      v_ = c.v_mps;
      omega_ = c.omega_radps;
    });
    bus_.subscribe<activeslam::episode_event_t>(ch_.event, [this](const activeslam::episode_event_t& e) {
      events_.emplace_back(steady_us(), e.type);
    });
  }

  // What the drivers send, for one phase of a scenario.
  struct Phase {
    double seconds = 1;
    bool scan = true, odom = true;
    float ahead_m = std::numeric_limits<float>::infinity();  // beams within ±20° of ahead
    std::int64_t utime_offset_us = 0;
    int garbage_per_s = 0;
    // Ends the phase early once this holds (checked after every message).
    std::function<bool()> until;
  };
  static Phase for_s(double s) {
    Phase p;
    p.seconds = s;
    return p;
  }
  /// Drives (clear way, all inputs) for at most 20 s, ending as soon as the robot is
  /// commanded forward.
  void until_moving() {
    Phase ph = for_s(20);
    ph.until = [this] { return moving(); };
    run(ph);
  }
  /// A scenario's start: moving, then 2 s more of normal driving, so there is a map and a
  /// trajectory for the fault to lose.
  void warm_up() {
    until_moving();
    run(for_s(2));
  }

  /// Runs a phase; returns the monotonic time of its first SCAN (or its start).
  std::int64_t run(const Phase& ph) {
    const std::int64_t t0 = steady_us();
    std::int64_t first_scan = -1, next_sensor = t0, next_garbage = t0, next_goal = t0;
    const std::int64_t garbage_period = ph.garbage_per_s > 0 ? 1'000'000 / ph.garbage_per_s : 0;
    for (;;) {
      const std::int64_t now = steady_us();
      if (now - t0 >= static_cast<std::int64_t>(ph.seconds * 1e6)) break;
      if (ph.until && ph.until()) break;
      if (now >= next_goal) {
        activeslam::goal_t g;
        g.utime = 1;  // one goal: the same utime on every repeat
        g.x_m = 50.0;
        g.y_m = 0.0;
        g.tolerance_m = 0.3;
        g.frame_id = "map";
        bus_.publish(ch_.goal, g);
        next_goal = now + 1'000'000;
      }
      if (now >= next_sensor) {
        integrate((now - last_odom_us_) * 1e-6);
        last_odom_us_ = now;
        const std::int64_t utime = wall_us() + ph.utime_offset_us;
        if (ph.scan) {
          const activeslam::laser_scan_t m = scan(utime, ph.ahead_m);
          last_scan_us_ = steady_us();  // as it goes out: an answer cannot come before
          if (first_scan < 0) first_scan = last_scan_us_;
          bus_.publish(ch_.scan, m);
        }
        if (ph.odom) {
          activeslam::odometry_t o;
          o.utime = utime;
          o.x_m = X_.x;
          o.y_m = X_.y;
          o.yaw_rad = X_.yaw;
          o.frame_id = "odom";
          o.child_frame_id = "base_link";
          o.v_mps = v_;
          o.omega_radps = omega_;
          bus_.publish(ch_.odom, o);
        }
        next_sensor += period_us_;
      }
      if (garbage_period > 0 && now >= next_garbage) {
        std::uniform_int_distribution<int> byte(0, 255), len(0, 64);
        std::vector<std::uint8_t> junk(static_cast<std::size_t>(len(rng_)));
        for (auto& b : junk) b = static_cast<std::uint8_t>(byte(rng_));
        bus_.publish_raw(garbage_sent_ % 2 ? ch_.odom : ch_.scan, junk.data(), junk.size());
        ++garbage_sent_;
        next_garbage += garbage_period;
      }
      std::int64_t wait = next_sensor - steady_us();
      if (garbage_period > 0) wait = std::min(wait, next_garbage - steady_us());
      bus_.handle(static_cast<int>(std::clamp<std::int64_t>(wait / 1000, 0, 5)));
      while (bus_.handle_pending() > 0) {
      }
    }
    return first_scan >= 0 ? first_scan : t0;
  }

  bool moving() const { return !cmds_.empty() && cmds_.back().v_mps > 0.0; }
  bool standing() const { return !cmds_.empty() && cmds_.back().v_mps == 0.0 && cmds_.back().omega_radps == 0.0; }
  std::size_t cmd_count() const { return cmds_.size(); }
  const std::vector<Cmd>& cmds() const { return cmds_; }
  std::int64_t last_scan_us() const { return last_scan_us_; }
  std::uint64_t garbage_sent() const { return garbage_sent_; }
  int events_of(std::int8_t type, std::int64_t after_us) const {
    return static_cast<int>(std::count_if(events_.begin(), events_.end(),
                                          [&](const auto& e) { return e.second == type && e.first >= after_us; }));
  }
  /// The first command at or after `t_us` that satisfies pred; -1 when none.
  template <class P>
  std::int64_t first_cmd_after(std::int64_t t_us, P pred) const {
    for (const auto& c : cmds_)
      if (c.t_us >= t_us && pred(c)) return c.t_us;
    return -1;
  }
  /// |period - nominal| of the commands received in [from, to), ms.
  std::vector<double> jitter_ms(std::int64_t from_us, std::int64_t to_us, double nominal_ms) const {
    std::vector<double> j;
    for (std::size_t i = 1; i < cmds_.size(); ++i)
      if (cmds_[i - 1].t_us >= from_us && cmds_[i].t_us < to_us)
        j.push_back(std::abs((cmds_[i].t_us - cmds_[i - 1].t_us) * 1e-3 - nominal_ms));
    return j;
  }

 private:
  void integrate(double dt_s) {
    if (dt_s <= 0 || dt_s > 1) return;
    X_.x += v_ * std::cos(X_.yaw) * dt_s;
    X_.y += v_ * std::sin(X_.yaw) * dt_s;
    X_.yaw = wrap_angle(X_.yaw + omega_ * dt_s);
  }
  activeslam::laser_scan_t scan(std::int64_t utime, float ahead_m) const {
    // A round room of 6 m radius about the start, seen from the integrated pose, and what
    // the phase puts ahead.
    sensors::LaserScan s;
    s.utime = utime;
    s.angle_min_rad = -kPi;
    s.angle_increment_rad = 2 * kPi / 360;
    s.range_min_m = 0.15;
    s.range_max_m = 12;
    for (int i = 0; i < 360; ++i) {
      const double a = X_.yaw + s.angle_min_rad + i * s.angle_increment_rad;
      const double dx = std::cos(a), dy = std::sin(a);
      const double b = X_.x * dx + X_.y * dy, c = X_.x * X_.x + X_.y * X_.y - 36.0;
      float r = static_cast<float>(-b + std::sqrt(std::max(0.0, b * b - c)));
      if (std::abs(s.angle_min_rad + i * s.angle_increment_rad) <= 20 * kPi / 180) r = std::min(r, ahead_m);
      s.ranges_m.push_back(r);
    }
    return bus::to_lcm(s, 0.1);
  }

  bus::Bus bus_;
  bus::channel::Names ch_;
  std::int64_t period_us_;
  std::mt19937_64 rng_;
  std::vector<Cmd> cmds_;
  std::vector<std::pair<std::int64_t, std::int8_t>> events_;
  Pose2 X_;
  double v_ = 0, omega_ = 0;
  std::int64_t last_odom_us_ = steady_us(), last_scan_us_ = -1;
  std::int64_t wall_minus_steady_us_ = wall_us() - steady_us();
  std::uint64_t garbage_sent_ = 0;
};

using Event = activeslam::episode_event_t;

nlohmann::json timing(Probe& p, double control_period_ms, double seconds) {
  nlohmann::json j;
  p.warm_up();
  j["moving_before_test"] = p.moving();
  const std::size_t before = p.cmd_count();
  const std::int64_t a = steady_us();
  p.run(Probe::for_s(seconds));
  const std::int64_t b = steady_us();
  j["commands"] = p.cmd_count() - before;
  j["expected_commands"] = (b - a) * 1e-3 / control_period_ms;
  const auto jit = p.jitter_ms(a, b, control_period_ms);
  j["period_jitter_ms"] = {{"n", jit.size()}, {"median", percentile(jit, 0.5)}, {"p99", percentile(jit, 0.99)},
                          {"max", percentile(jit, 1.0)}};
  p.until_moving();
  j["moving_before_obstacle"] = p.moving();
  // An obstacle 0.25 m from the lidar: 0.07 m from the footprint, inside the stop distance.
  const std::int64_t obstacle = steady_us();
  const std::int64_t stopped_at = [&] {
    Probe::Phase ph = Probe::for_s(1);  // the whole second: the EVENT follows the stop
    ph.ahead_m = 0.25f;
    const std::int64_t first = p.run(ph);
    return p.first_cmd_after(first, [](const Cmd& c) { return c.v_mps <= 0.0; }) - first;
  }();
  j["estop_ms"] = stopped_at >= 0 ? stopped_at * 1e-3 : -1.0;
  j["estop_event"] = p.events_of(Event::EMERGENCY_STOP, obstacle) > 0;
  p.until_moving();
  j["moving_before_silence"] = p.moving();
  const std::int64_t last_scan = p.last_scan_us();
  Probe::Phase quiet = Probe::for_s(2);
  quiet.scan = quiet.odom = false;
  p.run(quiet);
  const std::int64_t zero = p.first_cmd_after(last_scan, [](const Cmd& c) { return c.v_mps == 0.0 && c.omega_radps == 0.0; });
  j["stale_stop_s"] = zero >= 0 ? (zero - last_scan) * 1e-6 : -1.0;
  j["stale_event"] = p.events_of(Event::STALE_INPUT, last_scan) > 0;
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"activeslam_robot_probe: scripted drivers for activeslam_robot, measuring what comes back"};
  std::string url = bus::default_lcm_url(), out, scenario;
  double rate_hz = 10, control_rate_hz = 5, seconds = 10;
  std::uint64_t seed = 1;
  cli.add_option("--scenario", scenario, "timing | clock_jumps | garbage | scan_only")->required()
      ->check(CLI::IsMember({"timing", "clock_jumps", "garbage", "scan_only"}));
  cli.add_option("--lcm-url", url, "LCM URL");
  cli.add_option("--rate-hz", rate_hz, "SCAN/ODOM rate")->check(CLI::Range(1.0, 100.0));
  cli.add_option("--control-rate-hz", control_rate_hz, "the robot's control rate (for the jitter)")
      ->check(CLI::Range(1.0, 100.0));
  cli.add_option("--seconds", seconds, "length of the measured phase")->check(CLI::Range(1.0, 3600.0));
  cli.add_option("--seed", seed, "seeds the garbage");
  cli.add_option("--out", out, "json file (default: stdout)");
  CLI11_PARSE(cli, argc, argv);

  try {
    Probe p(url, rate_hz, seed);
    nlohmann::json j;
    j["scenario"] = scenario;
    if (scenario == "timing") {
      j.update(timing(p, 1000.0 / control_rate_hz, seconds));
    } else if (scenario == "clock_jumps") {
      p.warm_up();
      j["moving_before"] = p.moving();
      const std::size_t before = p.cmd_count();
      const std::int64_t a = steady_us();
      for (std::int64_t offset_us : {-3'600'000'000LL, 3'600'000'000LL, 0LL}) {
        Probe::Phase ph = Probe::for_s(2);
        ph.utime_offset_us = offset_us;
        p.run(ph);
      }
      const double s = (steady_us() - a) * 1e-6;
      j["commands"] = p.cmd_count() - before;
      j["expected_commands"] = s * control_rate_hz;
      bool finite = true;
      for (const auto& c : p.cmds()) finite = finite && std::isfinite(c.v_mps) && std::isfinite(c.omega_radps);
      j["all_finite"] = finite;
      j["moving_after"] = p.moving();
    } else if (scenario == "garbage") {
      p.warm_up();
      const std::size_t before = p.cmd_count();
      const std::int64_t a = steady_us();
      Probe::Phase ph = Probe::for_s(seconds);
      ph.garbage_per_s = 1000;
      p.run(ph);
      const std::int64_t b = steady_us();
      j["garbage_sent"] = p.garbage_sent();
      j["commands"] = p.cmd_count() - before;
      j["expected_commands"] = (b - a) * 1e-6 * control_rate_hz;
      const auto jit = p.jitter_ms(a, b, 1000.0 / control_rate_hz);
      j["period_jitter_ms"] = {{"n", jit.size()}, {"median", percentile(jit, 0.5)}, {"p99", percentile(jit, 0.99)}};
      j["moving_after"] = p.moving();
    } else {  // scan_only
      p.warm_up();
      j["moving_before"] = p.moving();
      const std::int64_t a = steady_us();
      Probe::Phase ph = Probe::for_s(3);
      ph.odom = false;
      p.run(ph);
      const std::int64_t zero = p.first_cmd_after(a, [](const Cmd& c) { return c.v_mps == 0.0 && c.omega_radps == 0.0; });
      j["stop_s"] = zero >= 0 ? (zero - a) * 1e-6 : -1.0;
      bool zero_after = zero >= 0;
      for (const auto& c : p.cmds())
        if (zero >= 0 && c.t_us > zero) zero_after = zero_after && c.v_mps == 0.0 && c.omega_radps == 0.0;
      j["all_zero_after_stop"] = zero_after;
      j["stale_event"] = p.events_of(Event::STALE_INPUT, a) > 0;
    }
    if (out.empty()) {
      std::cout << j.dump(2) << '\n';
    } else {
      std::ofstream f(out);
      f << j.dump(2) << '\n';
      if (!f) throw std::runtime_error("cannot write " + out);
    }
  } catch (const std::exception& e) {
    std::cerr << "activeslam_robot_probe: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
