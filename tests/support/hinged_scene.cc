// Analytic hinged chains for the tests.
#include "hinged_scene.h"

#include <Eigen/Geometry>

#include <cmath>

namespace armature::testing {

double PortableRandom::uniform() { return engine_() / 4294967296.0; }

double PortableRandom::normal() {
  const double u = 1.0 - uniform();  // (0, 1]
  const double v = uniform();
  return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * M_PI * v);
}

namespace {

// Grid points inside [x0, x1] × [−w/2, w/2], jittered by up to a fifth of the step so that no
// four points are cocircular (the Delaunay triangulation is then unique).
std::vector<Eigen::Vector2d> link_points(double x0, double x1, double width, double spacing,
                                         PortableRandom& random) {
  std::vector<Eigen::Vector2d> out;
  const int nx = static_cast<int>(std::floor((x1 - x0) / spacing)) + 1;
  const int ny = static_cast<int>(std::floor(width / spacing)) + 1;
  const double ox = x0 + 0.5 * ((x1 - x0) - (nx - 1) * spacing);
  const double oy = -0.5 * (ny - 1) * spacing;
  for (int ix = 0; ix < nx; ++ix) {
    for (int iy = 0; iy < ny; ++iy) {
      const double jx = (random.uniform() - 0.5) * 0.4 * spacing;
      const double jy = (random.uniform() - 0.5) * 0.4 * spacing;
      out.emplace_back(ox + ix * spacing + jx, oy + iy * spacing + jy);
    }
  }
  return out;
}

}  // namespace

Scene make_chain(const ChainSceneOptions& o) {
  PortableRandom random(o.seed);
  std::vector<std::vector<Eigen::Vector2d>> p_link(o.links);  // points in each link's frame
  Scene scene;
  for (int j = 0; j < o.links; ++j) {
    p_link[j] = link_points(o.clearance, o.length - o.clearance, o.width, o.spacing, random);
    scene.part_of_point.insert(scene.part_of_point.end(), p_link[j].size(), j);
  }
  scene.joint_tracks.assign(o.links - 1, std::vector<Eigen::Vector2d>(o.frames));
  std::vector<std::vector<Eigen::Vector2d>> frames(o.frames);
  for (int t = 0; t < o.frames; ++t) {
    const double s = o.frames > 1 ? static_cast<double>(t) / (o.frames - 1) : 0.0;
    Eigen::Vector2d origin = o.origin + s * o.drift;  // proximal end of link j
    double angle = o.root_turn * s;
    for (int j = 0; j < o.links; ++j) {
      if (j > 0) {
        scene.joint_tracks[j - 1][t] = origin;
        angle += o.swing * std::sin(2 * M_PI * s * (1.0 + 0.5 * j) + j);
      }
      const Eigen::Rotation2Dd world_R_link(angle);
      for (const auto& p : p_link[j]) {
        Eigen::Vector2d p_world = origin + world_R_link * p;
        if (o.sigma > 0) p_world += o.sigma * Eigen::Vector2d(random.normal(), random.normal());
        frames[t].push_back(p_world);
      }
      origin += world_R_link * Eigen::Vector2d(o.length, 0);
    }
  }
  scene.tracks = Trajectories::from_frames(frames);
  return scene;
}

Scene make_spinner_and_slider(int frames) {
  PortableRandom random(3);
  const auto spinner = link_points(-60, 60, 60, 14, random);
  const auto slider = link_points(-60, 60, 60, 14, random);
  Scene scene;
  scene.part_of_point.assign(spinner.size(), 0);
  scene.part_of_point.insert(scene.part_of_point.end(), slider.size(), 1);
  std::vector<std::vector<Eigen::Vector2d>> p(frames);
  for (int t = 0; t < frames; ++t) {
    const double s = static_cast<double>(t) / (frames - 1);
    const Eigen::Rotation2Dd spin(4.0 * s);
    for (const auto& q : spinner) p[t].push_back(Eigen::Vector2d(150, 240) + spin * q);
    for (const auto& q : slider) p[t].push_back(Eigen::Vector2d(420 + 60 * s, 120 + 240 * s) + q);
  }
  scene.tracks = Trajectories::from_frames(p);
  return scene;
}

}  // namespace armature::testing
