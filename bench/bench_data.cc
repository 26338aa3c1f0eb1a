// Seeded benchmark inputs.
#include "bench_data.h"

#include "armature/synth/random.h"

#include <Eigen/Geometry>

#include <cmath>

namespace armature::bench {
namespace {

constexpr double kLength = 200, kWidth = 60, kAreaPerPoint = 100;

// Pose of link j (of the given length) at normalised time s: hinge and angle, each hinge
// swinging by its own sine.
void chain_pose(int links, double length, double s, std::vector<Eigen::Vector2d>* hinge,
                std::vector<double>* angle) {
  hinge->resize(links);
  angle->resize(links);
  Eigen::Vector2d h(100 + 80 * s, 400);
  double a = 0.3 * s;
  for (int j = 0; j < links; ++j) {
    if (j > 0) a += 0.9 * std::sin(2 * M_PI * (1 + 0.3 * j) * s + j);
    (*hinge)[j] = h;
    (*angle)[j] = a;
    h += Eigen::Rotation2Dd(a) * Eigen::Vector2d(length, 0);
  }
}

}  // namespace

Trajectories chain_tracks(int points, int frames, int links, uint64_t seed) {
  synth::Random random(seed, 1);
  const double scale = std::sqrt(points * kAreaPerPoint / (links * kLength * kWidth));
  const double length = scale * kLength, width = scale * kWidth;
  std::vector<Eigen::Vector2d> local(points);
  std::vector<int> link(points);
  for (int i = 0; i < points; ++i) {
    link[i] = i * links / points;
    local[i] = {random.uniform(10, length - 10), random.uniform(-0.5, 0.5) * width};
  }
  std::vector<std::vector<Eigen::Vector2d>> p(frames);
  std::vector<Eigen::Vector2d> hinge;
  std::vector<double> angle;
  for (int t = 0; t < frames; ++t) {
    chain_pose(links, length, static_cast<double>(t) / (frames - 1), &hinge, &angle);
    for (int i = 0; i < points; ++i) {
      p[t].push_back(hinge[link[i]] + Eigen::Rotation2Dd(angle[link[i]]) * local[i] +
                     0.5 * Eigen::Vector2d(random.normal(), random.normal()));
    }
  }
  return Trajectories::from_frames(p);
}

std::vector<Part> chain_parts(int count, int frames, uint64_t) {
  std::vector<Part> parts(count);
  std::vector<Eigen::Vector2d> hinge;
  std::vector<double> angle;
  for (Part& p : parts) p.orientation.resize(frames);
  for (int t = 0; t < frames; ++t) {
    chain_pose(count, kLength, static_cast<double>(t) / (frames - 1), &hinge, &angle);
    for (int j = 0; j < count; ++j) {
      parts[j].orientation[t] = angle[j];
      parts[j].centroid.push_back(hinge[j] + Eigen::Rotation2Dd(angle[j]) * Eigen::Vector2d(kLength / 2, 3));
    }
  }
  return parts;
}

}  // namespace armature::bench
