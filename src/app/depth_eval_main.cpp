// activeslam_depth_eval: the FCRN depth network through OpenCV DNN (the DepthNet camera mode
// runs) on camera frames from held-out random worlds, with the standard monocular-depth
// metrics against the true depth, beside FCRN's published NYU Depth v2 figures. --parity
// checks the network against PyTorch's output on the reference frame instead.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>

#include "activeslam/training/camera_frames.hpp"
#include "activeslam/common/config_error.hpp"
#include "activeslam/sensors/depth_net.hpp"

using namespace activeslam;

int main(int argc, char** argv) {
  CLI::App app{"Evaluate the FCRN depth network (OpenCV DNN) on held-out rendered worlds"};
  std::string model = "fcrn_depth", out;
  int frames = 1000, every = 4;
  std::uint64_t seed_base = 1ULL << 62;  // the test worlds; training renders from seed * 10^9
  bool parity = false;
  app.add_option("--model", model, "network, its card, or a name in models/")->capture_default_str();
  app.add_option("--frames", frames, "frames to evaluate")->check(CLI::Range(1, 1000000))->capture_default_str();
  app.add_option("--every", every, "a frame every this many steps of a drive")->check(CLI::Range(1, 1000));
  app.add_option("--seed", seed_base, "world seed of the first world")->capture_default_str();
  app.add_flag("--parity", parity, "compare with PyTorch's output on the reference frame (max |diff| <= 1e-4)");
  app.add_option("--out", out, "write the metrics as JSON here");
  CLI11_PARSE(app, argc, argv);
  try {
    sensors::DepthNet net(model);
    if (parity) {
      const double d = sensors::check_depth_reference(net);
      std::cout << net.card().name << ": OpenCV DNN vs PyTorch on " << net.card().reference_path
                << ": max |difference| " << d << " m\n";
      return d <= 1e-4 ? 0 : 1;
    }
    const sensors::Camera camera{sensors::CameraParams{}};
    net.check_camera(camera);
    training::DriveFramesParams dp;
    dp.frames = frames;
    dp.seed = seed_base;
    dp.every = every;
    double abs_rel = 0, sq = 0, log10 = 0;
    std::size_t n = 0, d1 = 0, d2 = 0, d3 = 0;
    std::vector<float> pred;
    training::drive_frames(dp, camera.params(), [&](const sensors::CameraFrame& f) {
      net.predict(f, pred);
      for (size_t i = 0; i < pred.size(); ++i) {
        const double p = std::max(0.05, static_cast<double>(pred[i])), t = f.depth_m[i];
        abs_rel += std::abs(p - t) / t;
        sq += (p - t) * (p - t);
        log10 += std::abs(std::log10(p) - std::log10(t));
        const double r = std::max(p / t, t / p);
        d1 += r < 1.25;
        d2 += r < 1.25 * 1.25;
        d3 += r < 1.25 * 1.25 * 1.25;
        ++n;
      }
    });
    const double N = static_cast<double>(n);
    nlohmann::json j = {{"model", net.card().name}, {"frames", frames}, {"seed_base", seed_base},
                        {"every", every}, {"pixels", n},
                        {"rel", abs_rel / N}, {"rms_m", std::sqrt(sq / N)}, {"log10", log10 / N},
                        {"delta_1_25", d1 / N}, {"delta_1_25_2", d2 / N}, {"delta_1_25_3", d3 / N},
                        {"nyu_fcrn", {{"rel", 0.127}, {"rms_m", 0.573}, {"delta_1_25", 0.811},
                                      {"delta_1_25_2", 0.953}, {"delta_1_25_3", 0.988}}}};
    std::cout << std::fixed << std::setprecision(3) << net.card().name << " on " << frames
              << " held-out frames (worlds from seed " << seed_base << "), OpenCV DNN:\n"
              << "  rel " << abs_rel / N << "  rms " << std::sqrt(sq / N) << " m  log10 " << log10 / N
              << "  delta<1.25 " << d1 / N << "  <1.25^2 " << d2 / N << "  <1.25^3 " << d3 / N << "\n"
              << "  FCRN on NYU Depth v2 (Laina et al. 2016): rel 0.127  rms 0.573 m  delta<1.25 0.811"
                 "  <1.25^2 0.953  <1.25^3 0.988\n";
    if (!out.empty()) {
      std::ofstream o(out);
      o << j.dump(2) << '\n';
      if (!o) {
        std::cerr << "activeslam_depth_eval: cannot write " << out << '\n';
        return 1;
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "activeslam_depth_eval: " << e.what() << '\n';
    return 2;
  }
  return 0;
}
