// Analytic hinged chains for the tests and the benchmarks.
#include "armature/synth/analytic.h"

#include "armature/synth/random.h"

#include <Eigen/Geometry>

#include <cmath>
#include <tuple>

namespace armature::synth {

namespace {

// Grid points inside [x0, x1] × [−w/2, w/2], jittered by up to a fifth of the step so that no
// four points are cocircular (the Delaunay triangulation is then unique).
std::vector<Eigen::Vector2d> link_points(double x0, double x1, double width, double spacing,
                                         Random& random) {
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
  Random random(o.seed, 1);
  std::vector<std::vector<Eigen::Vector2d>> p_link(o.links);  // points in each link's frame
  Scene scene;
  for (int j = 0; j < o.links; ++j) {
    if (o.uniform_points > 0) {
      const int first = (j * o.uniform_points + o.links - 1) / o.links;  // least i of link j
      const int last = ((j + 1) * o.uniform_points + o.links - 1) / o.links;
      for (int k = first; k < last; ++k) {
        const double x = random.uniform(o.clearance, o.length - o.clearance);
        p_link[j].emplace_back(x, random.uniform(-0.5, 0.5) * o.width);
      }
    } else {
      p_link[j] = link_points(o.clearance, o.length - o.clearance, o.width, o.spacing, random);
    }
    scene.part_of_point.insert(scene.part_of_point.end(), p_link[j].size(), j);
  }
  scene.joint_tracks.assign(o.links - 1, std::vector<Eigen::Vector2d>(o.frames));
  scene.hinge.assign(o.links, std::vector<Eigen::Vector2d>(o.frames));
  scene.angle.assign(o.links, Eigen::VectorXd(o.frames));
  std::vector<std::vector<Eigen::Vector2d>> frames(o.frames);
  for (int t = 0; t < o.frames; ++t) {
    const double s = o.frames > 1 ? static_cast<double>(t) / (o.frames - 1) : 0.0;
    Eigen::Vector2d origin = o.origin + s * o.drift;  // proximal end of link j
    double angle = o.root_turn * s;
    for (int j = 0; j < o.links; ++j) {
      if (j > 0) {
        scene.joint_tracks[j - 1][t] = origin;
        angle += o.swing * std::sin(2 * M_PI * (1 + o.frequency_step * j) * s + j);
      }
      scene.hinge[j][t] = origin;
      scene.angle[j][t] = angle;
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

ChainSceneOptions chain_options(int links, int frames, double sigma) {
  ChainSceneOptions o;
  std::tie(o.links, o.frames, o.sigma) = std::tie(links, frames, sigma);
  return o;
}

Scene make_spinner_and_slider(int frames) {
  Random random(3, 1);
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

std::vector<Part> chain_link_parts(const Scene& scene, double length, double offset) {
  std::vector<Part> parts(scene.angle.size());
  for (size_t j = 0; j < parts.size(); ++j) {
    parts[j].orientation = scene.angle[j];
    for (Eigen::Index t = 0; t < scene.angle[j].size(); ++t) {
      parts[j].centroid.push_back(scene.hinge[j][t] +
                                  Eigen::Rotation2Dd(scene.angle[j][t]) * Eigen::Vector2d(length / 2, offset));
    }
  }
  return parts;
}

}  // namespace armature::synth
