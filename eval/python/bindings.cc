// The Python module armature._armature: numpy arrays in and out of the library. The package
// (armature/__init__.py) turns keyword settings into the JSON the settings tables read and the
// JSON results into Python objects.
#include "armature/eval/hopkins.h"
#include "armature/eval/score.h"
#include "armature/extract.h"
#include "armature/model_json.h"
#include "armature/motion.h"
#include "armature/trajectories_io.h"
#include "armature/synth/features.h"
#include "armature/synth/generate.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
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

// Rows of points as (rows, columns) doubles.
Array rows_of(const std::vector<Eigen::Vector2d>& points) {
  Array out({static_cast<py::ssize_t>(points.size()), py::ssize_t{2}});
  auto r = out.mutable_unchecked<2>();
  for (size_t t = 0; t < points.size(); ++t) {
    r(t, 0) = points[t].x();
    r(t, 1) = points[t].y();
  }
  return out;
}

py::array_t<int> pairs_of(const std::vector<std::array<int, 2>>& pairs) {
  py::array_t<int> out({static_cast<py::ssize_t>(pairs.size()), py::ssize_t{2}});
  for (size_t k = 0; k < pairs.size(); ++k) {
    out.mutable_at(k, 0) = pairs[k][0];
    out.mutable_at(k, 1) = pairs[k][1];
  }
  return out;
}

// The model as a dict of numpy arrays: ids and labels per point (−1: none; the tracks' points,
// or without tracks every point the model names, ascending), and per part its pose per frame
// (its frames as extract() fits them, frame_part: origin and angle, the frame its joints'
// local positions are in; for a model from a block of frames, frame_part's from the part's own
// tracks, which agree with extract()'s to the refit's convergence; NaN where the part has no
// frame, None without tracks).
py::dict model_dict(const Model& model, const Trajectories* tracks) {
  std::vector<int> ids;
  if (tracks) {
    ids = tracks->point_ids;
  } else {
    ids = model.unassigned;
    for (const ModelPart& mp : model.parts) ids.insert(ids.end(), mp.points.begin(), mp.points.end());
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  }
  std::map<int, int> index;
  for (size_t i = 0; i < ids.size(); ++i) index[ids[i]] = static_cast<int>(i);
  py::array_t<int> labels(static_cast<py::ssize_t>(ids.size()));
  for (size_t i = 0; i < ids.size(); ++i) labels.mutable_at(i) = -1;
  py::list parts;
  for (const ModelPart& mp : model.parts) {
    std::vector<int> members;
    for (int id : mp.points) {
      const int i = index.at(id);  // the model's own ids, or the tracks' (check_model_fits)
      labels.mutable_at(i) = mp.id;
      members.push_back(i);
    }
    py::object pose = py::none();
    if (tracks) {
      Array q({tracks->num_frames, 3});
      auto r = q.mutable_unchecked<2>();
      Part part;
      std::sort(members.begin(), members.end());
      const bool framed = frame_part(*tracks, members, &part, !model.block.empty());
      for (int t = 0; t < tracks->num_frames; ++t) {
        r(t, 0) = framed ? part.centroid[t].x() : std::nan("");
        r(t, 1) = framed ? part.centroid[t].y() : std::nan("");
        r(t, 2) = framed ? part.orientation[t] : std::nan("");
      }
      pose = q;
    }
    py::dict d;
    d["id"] = mp.id;
    d["object"] = mp.object;
    d["points"] = py::array_t<int>(static_cast<py::ssize_t>(mp.points.size()), mp.points.data());
    d["pose"] = pose;
    d["seen"] = pairs_of(mp.seen);
    parts.append(d);
  }
  py::list joints;
  for (const ModelJoint& j : model.joints) {
    py::dict d;
    d["parts"] = py::make_tuple(j.parts[0], j.parts[1]);
    d["inaccuracy"] = j.inaccuracy;
    d["local"] = rows_of({j.local_a, j.local_b});
    d["track"] = rows_of(j.track);
    d["seen"] = pairs_of(j.seen);
    joints.append(d);
  }
  py::dict out;
  out["ids"] = py::array_t<int>(static_cast<py::ssize_t>(ids.size()), ids.data());
  out["labels"] = labels;
  out["parts"] = parts;
  out["joints"] = joints;
  out["tree"] = pairs_of(model.tree);
  out["noise"] = model.motion_noise;
  out["block"] = model.block.empty() ? py::object(py::none()) : py::object(py::make_tuple(model.block[0], model.block[1]));
  out["json"] = model_to_json(model, false).dump(1);
  return out;
}

// The truth as a dict of numpy arrays: ids, labels (true part, −1: none), objects and kinds per
// point; parts with their parents and, when known, poses; joints and the tree (None when the
// truth says nothing of joints: a user's labels, a Hopkins sequence).
py::dict truth_dict(const synth::Truth& truth) {
  const size_t n = truth.points.size();
  py::array_t<int> ids(static_cast<py::ssize_t>(n)), labels(static_cast<py::ssize_t>(n)),
      objects(static_cast<py::ssize_t>(n));
  py::list kinds;
  for (size_t i = 0; i < n; ++i) {
    ids.mutable_at(i) = truth.points[i].id;
    labels.mutable_at(i) = truth.points[i].part;
    objects.mutable_at(i) = truth.points[i].object;
    kinds.append(synth::to_string(truth.points[i].kind));
  }
  py::list parts;
  for (const synth::TruthPart& p : truth.parts) {
    py::dict d;
    d["id"] = p.id;
    d["object"] = p.object;
    d["parent"] = p.parent;
    d["name"] = p.name;
    d["background"] = p.background;
    py::object pose = py::none();
    if (!p.pose.empty()) {
      Array q({static_cast<py::ssize_t>(p.pose.size()), py::ssize_t{3}});
      auto r = q.mutable_unchecked<2>();
      for (size_t t = 0; t < p.pose.size(); ++t) {
        for (int k = 0; k < 3; ++k) r(t, k) = p.pose[t][k];
      }
      pose = q;
    }
    d["pose"] = pose;
    parts.append(d);
  }
  py::object joints = py::none(), tree = py::none();
  if (truth.joints_given) {
    py::list list;
    std::vector<std::array<int, 2>> edges;
    for (const synth::TruthJoint& j : truth.joints) {
      py::dict d;
      d["parts"] = py::make_tuple(j.parts[0], j.parts[1]);
      d["track"] = rows_of(j.track);
      list.append(d);
      edges.push_back(j.parts);
    }
    joints = list;
    tree = pairs_of(edges);
  }
  py::dict out;
  out["frames"] = truth.frames;
  out["ids"] = ids;
  out["labels"] = labels;
  out["objects"] = objects;
  out["kinds"] = kinds;
  out["parts"] = parts;
  out["joints"] = joints;
  out["tree"] = tree;
  out["json"] = synth::truth_to_json(truth).dump(1);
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
        return model_dict(model, &t);
      },
      py::arg("tracks"), py::arg("visible"), py::arg("ids"), py::arg("settings"), py::arg("groups"));
  m.def(
      "synth",
      [](const std::string& settings) {
        synth::SynthOptions options;
        settings_from_json(synth::synth_settings(), Json::parse(settings), "settings", false, &options);
        const synth::SynthOutput out = synth::generate(options);
        return py::make_tuple(arrays_of(out.tracks), truth_dict(out.truth));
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
  m.def("read_truth", [](const std::string& path) { return truth_dict(eval::read_truth(path)); }, py::arg("path"));
  m.def(
      "read_model",
      [](const std::string& path, const py::object& tracks, const py::object& visible, const py::object& ids) {
        const Model model = read_model_json(path);
        if (tracks.is_none()) return model_dict(model, nullptr);
        const Trajectories t = trajectories_of(py::cast<Array>(tracks), visible, ids);
        check_model_fits(model, t, path, "tracks");
        return model_dict(model, &t);
      },
      py::arg("path"), py::arg("tracks"), py::arg("visible"), py::arg("ids"));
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
