#pragma once
// The one random-number source of the project. Every stochastic component owns an Rng
// derived from the run's seed with a fixed stream id, so that adding draws to one
// component never shifts another's sequence. The distributions are written here rather
// than taken from <random>, whose normal_distribution differs between standard libraries:
// the same seed must give a bit-identical run on every build.

#include <cmath>
#include <cstdint>
#include <random>

namespace activeslam {

/// SplitMix64 finaliser: spreads a (seed, stream) pair over the whole 64-bit space.
inline std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// Fixed stream ids, one per random source.
enum class RngStream : std::uint64_t {
  kLidar = 1,
  kOdometry = 2,
  kWorldGenerator = 3,
  kPolicy = 4,
  kSlam = 5,
  kCamera = 6,
  kOracle = 7,
};

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0) : engine_(seed) {}
  Rng(std::uint64_t run_seed, RngStream stream)
      : engine_(mix_seed(run_seed, static_cast<std::uint64_t>(stream))) {}

  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

  /// Uniform integer in [lo, hi], both inclusive.
  int uniform_int(int lo, int hi) {
    // The sum is taken in 64 bits: an offset past INT_MAX (a span wider than half the int
    // range) would overflow int on the way to a result that itself fits.
    const auto span = static_cast<std::uint64_t>(static_cast<std::int64_t>(hi) - lo + 1);
    return static_cast<int>(lo + static_cast<std::int64_t>(engine_() % span));
  }

  /// Standard normal sample (Box-Muller; the second value of each pair is kept).
  double gaussian() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = uniform();
    while (u1 <= 0.0) u1 = uniform();
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * 3.14159265358979323846 * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * 3.14159265358979323846 * u2);
  }

  double gaussian(double mean, double stddev) { return mean + stddev * gaussian(); }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace activeslam
