// Seeded random draws that are the same with every standard library: std::mt19937's output is
// fixed by the standard, the standard distributions are not, so the draws are made here.
#pragma once

#include <cstdint>
#include <random>

namespace armature::synth {

class Random {
 public:
  // One independent stream per (seed, stream) pair; stages draw from streams of their own so
  // that a change in one stage's draws does not shift another's.
  Random(uint64_t seed, uint32_t stream);
  double uniform();                        // [0, 1)
  double uniform(double lo, double hi);    // [lo, hi)
  int integer(int lo, int hi);             // [lo, hi], uniform
  double normal();                         // mean 0, standard deviation 1 (Box–Muller)

 private:
  std::mt19937 engine_;
};

}  // namespace armature::synth
