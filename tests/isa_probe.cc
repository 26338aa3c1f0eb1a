// Prints everything the extraction computes from two inputs — the demo's trajectories and a noisy
// analytic chain — as exact bits: the model JSON (coordinates with 17 digits) and a hash of every
// triangle signal and filter statistic. Built once against each build of the library (SIMD clones
// picked at load time, baseline x86-64 only, AVX2 only); tests/CMakeLists.txt compares the outputs.
#include "armature/extract.h"
#include "armature/model_json.h"
#include "armature/trajectories_io.h"
#include "armature/orientation.h"
#include "armature/synth/analytic.h"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <numeric>
#include <sstream>

namespace {

// FNV-1a over the bytes of the doubles.
uint64_t hash(const double* v, size_t n, uint64_t h = 1469598103934665603ull) {
  const auto* bytes = reinterpret_cast<const unsigned char*>(v);
  for (size_t i = 0; i < n * sizeof(double); ++i) h = (h ^ bytes[i]) * 1099511628211ull;
  return h;
}

void probe(const armature::Trajectories& tracks, const std::string& name, const std::string& dir) {
  using namespace armature;
  const Triangulation tri = triangulate(first_frame(tracks));
  const FilterResult filter = filter_triangles(tracks, tri, {}, 2);
  std::vector<int> every(tri.num_triangles());
  std::iota(every.begin(), every.end(), 0);
  const Signals signals = triangle_orientations(tracks, tri, every, {}, 2).signals;
  std::printf("%s signals %016llx filter %016llx noise %.17g\n", name.c_str(),
              static_cast<unsigned long long>(hash(signals.data(), signals.size())),
              static_cast<unsigned long long>(
                  hash(filter.length_variation.data(), filter.length_variation.size())),
              filter.length_noise);
  ExtractOptions options;
  options.num_threads = 2;
  const std::string path = dir + "/" + name + ".json";
  write_model_json(extract(tracks, options), path, false);
  std::ifstream in(path);
  std::cout << in.rdbuf() << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: isa_probe TRAJECTORIES.csv OUT_DIR\n");
    return 2;
  }
  try {
    probe(armature::read_trajectories_csv(argv[1]), "demo", argv[2]);
    armature::synth::ChainSceneOptions o;
    o.links = 4;
    o.frames = 237;
    o.sigma = 1.5;  // short edges turn by more than 22.5° between frames
    probe(armature::synth::make_chain(o).tracks, "noisy-chain", argv[2]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "isa_probe: %s\n", e.what());
    return 1;
  }
  return 0;
}
