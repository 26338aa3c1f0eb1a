// The Python module armature._armature: numpy arrays in and out of the library. The package
// (armature/__init__.py) turns keyword settings into the JSON the settings tables read and the
// JSON results into Python objects.
#include "armature/eval/score.h"
#include "armature/extract.h"
#include "armature/model_json.h"
#include "armature/motion.h"
#include "armature/trajectories_io.h"
#include "armature/synth/generate.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <map>
#include <string>

namespace py = pybind11;

namespace armature {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
using Mask = py::array_t<bool, py::array::c_style | py::array::forcecast>;

// tracks[t, i] = (x, y); visible[t, i] (None: every point in every frame); ids (None: 0..N-1).
Trajectories trajectories_of(const Array& tracks, const py::object& visible, const py::object& ids) {
  if (tracks.ndim() != 3 || tracks.shape(2) != 2) {
    throw Error("tracks: expected an array of shape (frames, points, 2), got " + std::to_string(tracks.ndim()) +
                " dimensions");
  }
  const int frames = static_cast<int>(tracks.shape(0)), n = static_cast<int>(tracks.shape(1));
  Trajectories out;
  out.num_frames = frames;
  out.point_ids.resize(n);
  for (int i = 0; i < n; ++i) out.point_ids[i] = i;
  if (!ids.is_none()) {
    const auto given = py::cast<py::array_t<int, py::array::c_style | py::array::forcecast>>(ids);
    if (given.ndim() != 1 || given.shape(0) != n) throw Error("ids: expected one id per point (" + std::to_string(n) + ")");
    for (int i = 0; i < n; ++i) out.point_ids[i] = given.at(i);
  }
  out.p_image.resize(static_cast<size_t>(n) * frames);
  const auto p = tracks.unchecked<3>();
  for (int i = 0; i < n; ++i) {
    for (int t = 0; t < frames; ++t) out.at(t, i) = Eigen::Vector2d(p(t, i, 0), p(t, i, 1));
  }
  if (!visible.is_none()) {
    const Mask mask = py::cast<Mask>(visible);
    if (mask.ndim() != 2 || mask.shape(0) != frames || mask.shape(1) != n) {
      throw Error("visible: expected a boolean array of shape (frames, points) = (" + std::to_string(frames) + ", " +
                  std::to_string(n) + ")");
    }
    const auto m = mask.unchecked<2>();
    bool all = true;
    for (int t = 0; t < frames; ++t) {
      for (int i = 0; i < n; ++i) all = all && m(t, i);
    }
    if (!all) {
      out.seen.assign(static_cast<size_t>(n) * frames, 0);
      for (int i = 0; i < n; ++i) {
        for (int t = 0; t < frames; ++t) {
          out.seen[static_cast<size_t>(i) * frames + t] = m(t, i);
          if (!m(t, i)) out.at(t, i) = Eigen::Vector2d::Constant(std::nan(""));
        }
      }
    }
  }
  validate_trajectories(out, "tracks");
  return out;
}

py::tuple arrays_of(const Trajectories& tracks) {
  const int frames = tracks.num_frames, n = tracks.num_points();
  Array positions({frames, n, 2});
  Mask visible({frames, n});
  py::array_t<int> ids(n);
  auto p = positions.mutable_unchecked<3>();
  auto v = visible.mutable_unchecked<2>();
  for (int i = 0; i < n; ++i) {
    ids.mutable_at(i) = tracks.point_ids[i];
    for (int t = 0; t < frames; ++t) {
      p(t, i, 0) = tracks.at(t, i).x();
      p(t, i, 1) = tracks.at(t, i).y();
      v(t, i) = tracks.visible(t, i);
    }
  }
  return py::make_tuple(positions, visible, ids);
}

// The model as a dict of numpy arrays: labels per point (−1: none), and per part its pose per
// frame (the least-squares rigid motion of its points seen in every frame: origin and angle,
// the frame its joints' local positions are in).
py::dict model_dict(const Model& model, const Trajectories& tracks) {
  std::map<int, int> index;
  for (int i = 0; i < tracks.num_points(); ++i) index[tracks.point_ids[i]] = i;
  py::array_t<int> labels(tracks.num_points());
  for (int i = 0; i < tracks.num_points(); ++i) labels.mutable_at(i) = -1;
  py::list parts;
  for (const ModelPart& mp : model.parts) {
    std::vector<int> complete;
    for (int id : mp.points) {
      labels.mutable_at(index.at(id)) = mp.id;
      if (tracks.seen_frames(index.at(id)) == tracks.num_frames) complete.push_back(index.at(id));
    }
    Array pose({tracks.num_frames, 3});
    auto q = pose.mutable_unchecked<2>();
    Part part;
    if (!complete.empty()) fit_rigid_frames(tracks, complete, &part);
    for (int t = 0; t < tracks.num_frames; ++t) {
      q(t, 0) = complete.empty() ? std::nan("") : part.centroid[t].x();
      q(t, 1) = complete.empty() ? std::nan("") : part.centroid[t].y();
      q(t, 2) = complete.empty() ? std::nan("") : part.orientation[t];
    }
    py::dict d;
    d["id"] = mp.id;
    d["object"] = mp.object;
    d["points"] = py::array_t<int>(static_cast<py::ssize_t>(mp.points.size()), mp.points.data());
    d["pose"] = pose;
    parts.append(d);
  }
  py::list joints;
  for (const ModelJoint& j : model.joints) {
    Array track({static_cast<int>(j.track.size()), 2});
    auto r = track.mutable_unchecked<2>();
    for (size_t t = 0; t < j.track.size(); ++t) {
      r(t, 0) = j.track[t].x();
      r(t, 1) = j.track[t].y();
    }
    Array local({2, 2});
    auto l = local.mutable_unchecked<2>();
    l(0, 0) = j.local_a.x();
    l(0, 1) = j.local_a.y();
    l(1, 0) = j.local_b.x();
    l(1, 1) = j.local_b.y();
    py::dict d;
    d["parts"] = py::make_tuple(j.parts[0], j.parts[1]);
    d["inaccuracy"] = j.inaccuracy;
    d["local"] = local;
    d["track"] = track;
    joints.append(d);
  }
  py::array_t<int> tree({static_cast<py::ssize_t>(model.tree.size()), py::ssize_t{2}});
  for (size_t k = 0; k < model.tree.size(); ++k) {
    tree.mutable_at(k, 0) = model.tree[k][0];
    tree.mutable_at(k, 1) = model.tree[k][1];
  }
  py::dict out;
  out["labels"] = labels;
  out["parts"] = parts;
  out["joints"] = joints;
  out["tree"] = tree;
  out["noise"] = model.motion_noise;
  out["json"] = model_to_json(model, false).dump(1);
  return out;
}

}  // namespace
}  // namespace armature

PYBIND11_MODULE(_armature, m) {
  using namespace armature;
  m.doc() = "armature: rigid parts, joints and kinematic trees from 2D trajectories";
  py::register_exception<Error>(m, "Error", PyExc_ValueError);
  m.def(
      "extract",
      [](const Array& tracks, const py::object& visible, const py::object& ids, const std::string& settings,
         int groups) {
        const Trajectories t = trajectories_of(tracks, visible, ids);
        ExtractOptions options;
        settings_from_json(extract_settings(), Json::parse(settings), "settings", false, &options);
        Model model;
        {
          py::gil_scoped_release release;
          model = extract(t, options, groups);
        }
        return model_dict(model, t);
      },
      py::arg("tracks"), py::arg("visible"), py::arg("ids"), py::arg("settings"), py::arg("groups"));
  m.def(
      "synth",
      [](const std::string& settings) {
        synth::SynthOptions options;
        settings_from_json(synth::synth_settings(), Json::parse(settings), "settings", false, &options);
        const synth::SynthOutput out = synth::generate(options);
        return py::make_tuple(arrays_of(out.tracks), synth::truth_to_json(out.truth).dump());
      },
      py::arg("settings"));
  m.def(
      "score",
      [](const std::string& truth, const std::string& model) {
        const eval::Metrics metrics =
            eval::score(synth::parse_truth_json(truth, "truth"), parse_model_json(model, "model"));
        return eval::metrics_to_json(metrics).dump();
      },
      py::arg("truth"), py::arg("model"));
  m.def("paper_settings", [] { return settings_to_json(extract_settings(), ExtractOptions::paper()).dump(); });
  m.def("read_trajectories", [](const std::string& path) { return arrays_of(read_trajectories(path)); },
        py::arg("path"));
  m.def(
      "write_trajectories",
      [](const std::string& path, const Array& tracks, const py::object& visible, const py::object& ids) {
        write_trajectories_csv(trajectories_of(tracks, visible, ids), path);
      },
      py::arg("path"), py::arg("tracks"), py::arg("visible"), py::arg("ids"));
}
