// Extracts the analytic three-link chain and prints each joint's largest error against its truth.
#include <armature/extract.h>
#include <armature/synth/analytic.h>

#include <algorithm>
#include <cstdio>

int main() {
  const armature::synth::Scene scene = armature::synth::make_chain(armature::synth::chain_options(3));
  const armature::Model model = armature::extract(scene.tracks, armature::ExtractOptions());
  std::printf("%zu parts, %zu joints\n", model.parts.size(), model.joints.size());
  for (const armature::ModelJoint& joint : model.joints) {
    double worst = 1e300;  // the truth hinge nearest to it, by its largest distance over frames
    for (const auto& truth : scene.joint_tracks) {
      double d = 0;
      for (size_t t = 0; t < truth.size(); ++t) d = std::max(d, (joint.track[t] - truth[t]).norm());
      worst = std::min(worst, d);
    }
    std::printf("joint %d-%d within 1e-6 px: %s\n", joint.parts[0], joint.parts[1], worst < 1e-6 ? "yes" : "no");
  }
}
