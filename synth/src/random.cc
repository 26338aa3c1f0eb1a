// Portable uniform, integer and normal draws from mt19937.
#include "armature/synth/random.h"

#include <cmath>

namespace armature::synth {

Random::Random(uint64_t seed, uint32_t stream) {
  // std::seed_seq's mixing is specified by the standard, so this is portable too.
  std::seed_seq seq{static_cast<uint32_t>(seed), static_cast<uint32_t>(seed >> 32), stream};
  engine_.seed(seq);
}

double Random::uniform() {
  // 53 random bits from two 32-bit outputs.
  const uint64_t hi = engine_() >> 5, lo = engine_() >> 6;
  return (hi * 67108864.0 + lo) / 9007199254740992.0;
}

double Random::uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

int Random::integer(int lo, int hi) {
  return lo + static_cast<int>(std::floor(uniform() * (hi - lo + 1)));
}

double Random::normal() {
  const double u = 1.0 - uniform();  // (0, 1]
  const double v = uniform();
  return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * M_PI * v);
}


}  // namespace armature::synth
