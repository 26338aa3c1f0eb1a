// Reading Hopkins 155 MAT files with matio.
#include "armature/eval/hopkins.h"

#include <matio.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>

namespace armature::eval {
namespace {

struct MatCloser {
  void operator()(mat_t* m) const { Mat_Close(m); }
};
struct VarFreer {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using VarPtr = std::unique_ptr<matvar_t, VarFreer>;

VarPtr read_double(mat_t* mat, const char* name, const std::string& path) {
  VarPtr v(Mat_VarRead(mat, name));
  if (!v) throw Error(path + ": no variable '" + name + "'");
  if (v->class_type != MAT_C_DOUBLE || v->isComplex || !v->data) {
    throw Error(path + ": variable '" + name + "' must be a real double array");
  }
  return v;
}

}  // namespace

HopkinsSequence read_hopkins_mat(const std::string& path, const std::string& name) {
  std::unique_ptr<mat_t, MatCloser> mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!mat) throw Error(path + ": cannot open as a MATLAB file");
  const VarPtr y = read_double(mat.get(), "y", path);
  if (y->rank != 3 || y->dims[0] != 3) throw Error(path + ": 'y' must be 3 × points × frames");
  const size_t points = y->dims[1], frames = y->dims[2];
  const VarPtr s = read_double(mat.get(), "s", path);
  if (static_cast<size_t>(s->nbytes / sizeof(double)) != points) {
    throw Error(path + ": 's' must hold one label per point (" + std::to_string(points) + ")");
  }
  HopkinsSequence seq;
  seq.name = name;
  const double* yd = static_cast<const double*>(y->data);
  std::vector<std::vector<Eigen::Vector2d>> p(frames, std::vector<Eigen::Vector2d>(points));
  for (size_t f = 0; f < frames; ++f) {
    for (size_t i = 0; i < points; ++i) {
      const double* h = yd + 3 * (i + points * f);  // column-major
      p[f][i] = Eigen::Vector2d(h[0], h[1]) / h[2];
    }
  }
  seq.tracks = Trajectories::from_frames(p);
  const double* sd = static_cast<const double*>(s->data);
  for (size_t i = 0; i < points; ++i) {
    if (!(sd[i] >= 1) || sd[i] != std::floor(sd[i])) {
      throw Error(path + ": 's' label of point " + std::to_string(i) + " must be an integer ≥ 1");
    }
    seq.labels.push_back(static_cast<int>(sd[i]) - 1);
  }
  seq.groups = *std::max_element(seq.labels.begin(), seq.labels.end()) + 1;
  validate_trajectories(seq.tracks, path);
  return seq;
}

std::vector<HopkinsSequence> read_hopkins_dir(const std::string& dir) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) throw Error(dir + ": not a directory");
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_directory() && fs::exists(entry.path() / (name + "_truth.mat"))) names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  if (names.empty()) throw Error(dir + ": no <name>/<name>_truth.mat sequences");
  std::vector<HopkinsSequence> out;
  for (const std::string& name : names) {
    out.push_back(read_hopkins_mat((fs::path(dir) / name / (name + "_truth.mat")).string(), name));
  }
  return out;
}

}  // namespace armature::eval
