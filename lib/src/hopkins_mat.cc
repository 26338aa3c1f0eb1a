// Hopkins 155 MAT files, read with matio.
#include "armature/trajectories_io.h"

#include <matio.h>

#include <algorithm>
#include <cmath>
#include <memory>

namespace armature {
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

HopkinsMat read_hopkins_mat(const std::string& path) {
  std::unique_ptr<mat_t, MatCloser> mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!mat) throw Error(path + ": cannot open as a MATLAB file");
  const VarPtr y = read_double(mat.get(), "y", path);
  if (y->rank != 3 || y->dims[0] != 3) throw Error(path + ": 'y' must be 3 × points × frames");
  const size_t points = y->dims[1], frames = y->dims[2];
  const VarPtr s = read_double(mat.get(), "s", path);
  if (static_cast<size_t>(s->nbytes / sizeof(double)) != points) {
    throw Error(path + ": 's' must hold one label per point (" + std::to_string(points) + ")");
  }
  if (points == 0 || frames == 0) throw Error(path + ": 'y' holds no points or no frames");
  HopkinsMat seq;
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
    if (!(sd[i] >= 1 && sd[i] <= static_cast<double>(points)) || sd[i] != std::floor(sd[i])) {
      throw Error(path + ": 's' label of point " + std::to_string(i) + " must be an integer in [1, " +
                  std::to_string(points) + "] (one group per point at most)");
    }
    seq.labels.push_back(static_cast<int>(sd[i]) - 1);
  }
  seq.groups = *std::max_element(seq.labels.begin(), seq.labels.end()) + 1;
  validate_trajectories(seq.tracks, path);
  return seq;
}

}  // namespace armature
