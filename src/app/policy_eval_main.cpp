// activeslam_policy_eval: runs a trained Q-network (ONNX through OpenCV DNN, the same
// QPolicy the robot runs) greedily on held-out random worlds, with the ground-truth pose, and
// reports how often it reaches the goal, collides or times out. Both cores: the episodes are
// split between threads, each with its own environment and network; the result does not
// depend on the thread count, nor on --shard: shards run anywhere (tools/ray_pipeline.py runs
// them on Ray) and --merge writes the result of the unsplit run from their files.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <mutex>
#include <thread>

#include "activeslam/training/training_env.hpp"
#include "activeslam/common/config_error.hpp"
#include "activeslam/policy/q_policy.hpp"
#include "activeslam/report/shards.hpp"

using namespace activeslam;

namespace {

struct EpisodeResult {
  std::uint64_t seed = 0;
  std::string outcome;
  int steps = 0;
  double reward = 0.0;
  double min_clearance_m = 0.0;
  int people = 0;
  std::string collided_with;
};

// The result of a run from its header (model, worlds, seeds) and every episode's row.
int report_results(const nlohmann::json& header, const std::vector<nlohmann::json>& rows,
                   const std::string& out) {
  int goal = 0, collision = 0, timeout = 0, with_people = 0, collided_with_people = 0,
      person_hits = 0;
  double steps = 0, reward = 0, clearance = 0;
  for (const auto& r : rows) {
    goal += r["outcome"] == "goal";
    collision += r["outcome"] == "collision";
    timeout += r["outcome"] == "timeout";
    const int people = r["people"];
    with_people += people > 0;
    collided_with_people += people > 0 && r["outcome"] == "collision";
    person_hits += r["collided_with"].get<std::string>().find("(person)") != std::string::npos;
    steps += r["steps"].get<int>();
    reward += r["reward"].get<double>();
    clearance += r["min_clearance_m"].get<double>();
  }
  const double n = static_cast<double>(rows.size());
  nlohmann::json j = header;
  j.update({{"success_rate", goal / n}, {"collision_rate", collision / n}, {"timeout_rate", timeout / n},
            // The paper reward has no goal: surviving is reaching max_steps without a collision.
            {"survival_rate", (n - collision) / n},
            {"episodes_with_people", with_people}, {"collisions_with_people_present", collided_with_people},
            {"collisions_with_a_person", person_hits},
            {"mean_steps", steps / n}, {"mean_reward", reward / n}, {"mean_min_clearance_m", clearance / n},
            {"per_episode", rows}});
  std::cout << std::fixed << std::setprecision(3) << j["model"].get<std::string>() << " ("
            << j["algo"].get<std::string>() << ", " << j["reward"].get<std::string>() << " reward) on "
            << rows.size() << " held-out worlds from seed " << j["seed_base"] << ":\n"
            << "  goal " << goal / n << "  collision " << collision / n << "  timeout "
            << timeout / n << "  mean steps " << steps / n << "  mean reward " << reward / n
            << "  mean min clearance " << clearance / n << " m\n";
  if (!out.empty()) {
    std::ofstream f(out);
    f << j.dump(2) << '\n';
    if (!f) {
      std::cerr << "activeslam_policy_eval: cannot write " << out << '\n';
      return 1;
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"activeslam_policy_eval: a trained policy on held-out random worlds"};
  std::string model, out;
  int episodes = 200, threads = 2;
  // Training world seeds are seed * 10^9 + k for small run seeds; these start far above.
  std::uint64_t seed_base = 1ULL << 62;
  sim::RandomWorldParams worlds;
  auto* model_opt = cli.add_option("--model", model, "model: models/NAME.onnx, its card NAME.yaml, or NAME");
  cli.add_option("--episodes", episodes, "episodes (one random world each)")->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  cli.add_option("--seed-base", seed_base, "first world seed (training never uses seeds >= 2^62)")
      ->capture_default_str();
  cli.add_option("--threads", threads, "worker threads")->capture_default_str()->check(CLI::Range(1, 64));
  cli.add_option("--people-max", worlds.people_max, "most walking people per world")->capture_default_str();
  cli.add_option("--static-max", worlds.static_max, "most static obstacles per world")->capture_default_str();
  cli.add_option("--out", out, "write the results as JSON here (with --shard: the shard file)");
  std::string shard_text;
  std::vector<std::string> merge_files;
  auto* shard_opt = cli.add_option("--shard", shard_text,
                                   "run shard K/N only: the episodes i with i % N == K; needs --out");
  cli.add_option("--merge", merge_files,
                 "run nothing: merge the shard files of one run (every K of N) into its result")
      ->excludes(shard_opt);
  std::string trace;
  cli.add_option("--trace", trace,
                 "write every step (t, robot x y yaw, action, people x y) as CSV to this file; "
                 "with --episodes 1 and --seed-base, one episode to look at");
  bool quiet = false, parity = false;
  cli.add_flag("--quiet", quiet, "no progress line");
  cli.add_flag("--parity", parity,
               "only check OpenCV DNN against PyTorch's Q-values in NAME.reference.csv (1e-4)");
  CLI11_PARSE(cli, argc, argv);
  if (!merge_files.empty()) {
    try {
      const auto m = report::merge_shards("activeslam_policy_eval", merge_files);
      return report_results(m.header, m.rows, out);
    } catch (const std::exception& e) {
      std::cerr << "activeslam_policy_eval: --merge: " << e.what() << '\n';
      return 2;
    }
  }
  if (model_opt->count() == 0) {
    std::cerr << "activeslam_policy_eval: --model is required\n";
    return 2;
  }
  report::ShardSpec shard;
  if (!shard_text.empty()) {
    try {
      shard = report::parse_shard(shard_text);
    } catch (const std::exception& e) {
      std::cerr << "activeslam_policy_eval: --shard: " << e.what() << '\n';
      return 2;
    }
    if (out.empty()) {
      std::cerr << "activeslam_policy_eval: --shard " << shard_text << " needs --out FILE\n";
      return 2;
    }
  }
  if (parity) {
    try {
      policy::QPolicy q(model);
      const std::string ref = policy::reference_path_for(q.card());
      const auto c = policy::check_reference(q, ref);
      const bool ok = c.rows > 0 && c.max_abs_error <= 1e-4;
      std::cout << q.card().name << ": " << c.rows << " reference rows, max |Q_opencv - Q_torch| = "
                << c.max_abs_error << (ok ? ", within 1e-4\n" : ", NOT within 1e-4\n");
      return ok ? 0 : 1;
    } catch (const std::exception& e) {
      std::cerr << "activeslam_policy_eval: " << e.what() << '\n';
      return 2;
    }
  }

  policy::ModelCard card;
  try {
    card = policy::QPolicy(model).card();  // loads and checks once before the threads start
  } catch (const std::exception& e) {
    std::cerr << "activeslam_policy_eval: " << e.what() << '\n';
    return 2;
  }
  training::TrainingEnvParams env_params;
  env_params.random = worlds;
  env_params.observation = card.observation;
  env_params.reward = card.reward;
  env_params.actions = card.action_set;  // the network's outputs index its card's table
  // A camera-trained network sees the pseudo-scan of the camera's true depth here, as in
  // training (activeslam_eval --sensor camera runs it on the FCRN's predicted depth).
  env_params.camera = card.sensor == sensors::SensorKind::kCamera;

  std::vector<int> mine;
  for (int i = 0; i < episodes; ++i)
    if (shard.contains(i)) mine.push_back(i);
  const int n_mine = static_cast<int>(mine.size());
  std::vector<EpisodeResult> results(static_cast<size_t>(n_mine));
  std::atomic<int> next{0}, done{0};
  std::mutex err_mu;
  std::string error;
  auto worker = [&] {
    try {
      policy::QPolicy q(model);
      training::TrainingEnv env(env_params);
      std::ofstream tf;
      if (!trace.empty()) tf.open(trace);
      auto trace_step = [&](int action) {
        if (!tf.is_open()) return;
        const auto& gt = env.simulator().ground_truth();
        tf << gt.utime * 1e-6 << ',' << gt.X_WR.x << ',' << gt.X_WR.y << ',' << gt.X_WR.yaw << ','
           << action;
        for (const auto& o : gt.obstacles)
          if (o.type == sim::ObstacleType::kPerson) tf << ',' << o.X_WO.x << ',' << o.X_WO.y;
        tf << '\n';
      };
      for (int k = next++; k < n_mine; k = next++) {
        EpisodeResult r;
        r.seed = seed_base + static_cast<std::uint64_t>(mine[static_cast<size_t>(k)]);
        std::vector<float> obs = env.reset(r.seed);
        for (const auto& o : env.simulator().world().obstacles)
          r.people += o.type == sim::ObstacleType::kPerson;
        r.min_clearance_m = env.simulator().clearance_m();
        while (true) {
          const int action = q.act(obs);
          trace_step(action);
          training::EnvStep s = env.step(action);
          r.reward += s.reward;
          ++r.steps;
          r.min_clearance_m = std::min(r.min_clearance_m, env.simulator().clearance_m());
          if (s.terminated || s.truncated) {
            r.outcome = s.outcome;
            r.collided_with = env.simulator().last_result().collided_with;
            break;
          }
          obs = std::move(s.observation);
        }
        results[static_cast<size_t>(k)] = r;
        const int d = ++done;
        if (!quiet && (d % 20 == 0 || d == n_mine)) std::cerr << "\r" << d << "/" << n_mine << std::flush;
      }
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(err_mu);
      error = e.what();
      next = n_mine;
    }
  };
  if (!trace.empty()) threads = 1;  // one writer
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (!quiet) std::cerr << '\n';
  if (!error.empty()) {
    std::cerr << "activeslam_policy_eval: " << error << '\n';
    return 1;
  }

  const nlohmann::json header = {
      {"model", card.name}, {"algo", card.algo}, {"sensor", card.sensor},
      {"reward", card.reward == policy::RewardKind::kGoal ? "goal" : "paper"},
      {"episodes", episodes}, {"seed_base", seed_base},
      {"worlds", {{"static_min", worlds.static_min}, {"static_max", worlds.static_max},
                  {"people_min", worlds.people_min}, {"people_max", worlds.people_max}}}};
  std::vector<nlohmann::json> rows;
  for (size_t k = 0; k < results.size(); ++k) {
    const auto& r = results[k];
    rows.push_back({{"seed", r.seed}, {"outcome", r.outcome}, {"steps", r.steps},
                    {"reward", r.reward}, {"min_clearance_m", r.min_clearance_m}, {"people", r.people},
                    {"collided_with", r.collided_with}});
    if (!shard_text.empty()) rows.back()["task"] = mine[k];
  }
  if (!shard_text.empty()) {
    try {
      report::write_shard(out, "activeslam_policy_eval", shard, episodes, header, std::move(rows));
    } catch (const std::exception& e) {
      std::cerr << "activeslam_policy_eval: " << e.what() << '\n';
      return 1;
    }
    std::cout << "shard " << shard.index << "/" << shard.count << ": " << n_mine << " of " << episodes
              << " episodes -> " << out << '\n';
    return 0;
  }
  return report_results(header, rows, out);
}
