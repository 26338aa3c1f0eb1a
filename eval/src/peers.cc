// The peers' models.
#include "armature/eval/peers.h"

#include "armature/ransac.h"
#include "armature/ssc.h"

#include <chrono>

namespace armature::eval {

Model peer_model(Peer peer, const Trajectories& input, int groups, uint64_t seed, const ExtractOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<int> dropped;
  const Trajectories complete = input.complete() ? Trajectories() : extractable_tracks(input, &dropped);
  const Trajectories& tracks = input.complete() ? input : complete;
  std::vector<int> labels;
  if (peer == Peer::kSsc) {
    SscOptions ssc;
    ssc.seed = seed;
    labels = ssc_labels(tracks, groups, ssc, options.num_threads);
  } else {
    RansacOptions ransac;
    ransac.seed = seed;
    labels = ransac_labels(tracks, groups, ransac);
  }
  Model model = model_of_partition(tracks, labels, options);
  model.num_points = input.num_points();
  model.incomplete = std::move(dropped);
  model.timings.total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return model;
}

}  // namespace armature::eval
