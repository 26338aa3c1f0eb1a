// Stage 5b's fits (motion.h): the least-squares planar rigid motion of a set of points and the
// least-squares affine subspace of their trajectories, from sums additive over points, with the
// residuals, freedoms and robust refits that every step of the stage reads: its rounds
// (motion.cc), its splitting (motion_split.cc) and its subspace steps (motion_subspace.cc).
#pragma once

#include "armature/parts.h"
#include "armature/types.h"
#include "median.h"
#include "subspace.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace armature::stage5b {

// Plane vectors as complex numbers, with the arithmetic written out: std::complex's operators
// guard against infinities through library calls (__muldc3, hypot) that cost more than the
// sums themselves here.
struct Complex {
  double re = 0, im = 0;
  Complex() = default;
  Complex(double r, double i) : re(r), im(i) {}
  Complex& operator+=(Complex o) {
    re += o.re;
    im += o.im;
    return *this;
  }
  friend Complex operator+(Complex a, Complex b) { return {a.re + b.re, a.im + b.im}; }
  friend Complex operator-(Complex a, Complex b) { return {a.re - b.re, a.im - b.im}; }
  friend Complex operator*(Complex a, Complex b) { return {a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re}; }
  friend Complex operator/(Complex a, double d) { return {a.re / d, a.im / d}; }
};
inline Complex conj(Complex a) { return {a.re, -a.im}; }
inline double norm(Complex a) { return a.re * a.re + a.im * a.im; }
inline double abs(Complex a) { return std::sqrt(norm(a)); }

inline Complex complex_of(const Eigen::Vector2d& p) { return {p.x(), p.y()}; }

// The sums that a rigid fit from frame 0 to frame t needs, additive over points: for points x
// (frame 0) and y (frame t), n, Σx, Σ|x|², and per frame Σy, Σ|y|², Σ conj(x)·y. Positions are
// taken relative to `origin` (frame 0's first point) to keep the sums' cancellation small.
struct RigidSums {
  double n = 0;
  Complex sx;
  double qx = 0;
  std::vector<Complex> sy, z;
  std::vector<double> qy;

  // The sums at frames[k] are the k-th entries.
  explicit RigidSums(size_t frames = 0) : sy(frames), z(frames), qy(frames) {}

  void add_point(const Trajectories& tracks, const std::vector<int>& frames, int i, Complex origin) {
    const Eigen::Vector2d* track = tracks.track(i);
    const Complex x = complex_of(track[0]) - origin;
    n += 1;
    sx += x;
    qx += norm(x);
    const Complex cx = conj(x);
    for (size_t k = 0; k < frames.size(); ++k) {
      const Complex y = complex_of(track[frames[k]]) - origin;
      sy[k] += y;
      qy[k] += norm(y);
      z[k] += cx * y;
    }
  }
  // Takes out a point added before (up to rounding).
  void add(const RigidSums& o) {
    n += o.n;
    sx += o.sx;
    qx += o.qx;
    for (size_t t = 0; t < sy.size(); ++t) {
      sy[t] += o.sy[t];
      qy[t] += o.qy[t];
      z[t] += o.z[t];
    }
  }
  size_t frames() const { return sy.size(); }
  // The centred cross sum at frame t, whose argument is the fit's rotation.
  Complex centred_z(size_t t) const { return z[t] - conj(sx) * sy[t] / n; }
  // Σ_t SSR_t: the least sum of squared residuals of a rigid motion per frame.
  double residual() const {
    double sum = 0;
    const double cx = qx - norm(sx) / n;
    for (size_t t = 0; t < sy.size(); ++t) sum += cx + qy[t] - norm(sy[t]) / n - 2 * abs(centred_z(t));
    return sum;
  }
};

// Σ_t SSR_t of the union of a and b, without forming it.
inline double union_residual(const RigidSums& a, const RigidSums& b) {
  const double n = a.n + b.n;
  const Complex sx = a.sx + b.sx;
  const double cx = a.qx + b.qx - norm(sx) / n;
  double sum = 0;
  for (size_t t = 0; t < a.sy.size(); ++t) {
    const Complex sy = a.sy[t] + b.sy[t];
    const Complex z = a.z[t] + b.z[t] - conj(sx) * sy / n;
    sum += cx + a.qy[t] + b.qy[t] - norm(sy) / n - 2 * abs(z);
  }
  return sum;
}

// The per-frame motion of a part's fit: y ≈ mean_y(t) + rotation(t) · (x − mean_x).
struct Motion {
  Complex mean_x;
  std::vector<Complex> mean_y, rotation;
};

inline Motion motion_of(const RigidSums& s) {
  Motion m;
  m.mean_x = s.sx / s.n;
  const size_t frames = s.sy.size();
  m.mean_y.resize(frames);
  m.rotation.resize(frames);
  for (size_t t = 0; t < frames; ++t) {
    m.mean_y[t] = s.sy[t] / s.n;
    const Complex c = s.centred_z(t);
    const double r = abs(c);
    m.rotation[t] = r > 0 ? c / r : Complex(1, 0);
  }
  return m;
}

// e_i(P): the RMS distance over the frames between point i and P's motion of its frame-0
// position (m's entries are at `frames`).
inline double point_residual(const Trajectories& tracks, const std::vector<int>& frames, int i, const Motion& m,
                      Complex origin) {
  const Eigen::Vector2d* track = tracks.track(i);
  const Complex x = complex_of(track[0]) - origin - m.mean_x;
  double sum = 0;
  for (size_t k = 0; k < frames.size(); ++k) {
    sum += norm(m.mean_y[k] + m.rotation[k] * x - (complex_of(track[frames[k]]) - origin));
  }
  return std::sqrt(sum / static_cast<double>(frames.size()));
}

// A fit to n points leaves 2n − 3 of their 2n coordinates' freedom per frame: the factor that
// corrects a point's residual for it, so that small parts' fits, which take in some of their
// noise, do not understate it; 0 when the fit leaves none.
inline double freedom(const RigidSums& s) { return s.n >= 2 ? std::sqrt(2 * s.n / (2 * s.n - 3)) : 0; }

// The affine model. Under an affine camera the trajectory of a point of a rigid body, as the
// vector of its 2F coordinates, lies in an affine subspace of dimension 3 that the body's
// motion spans (Tomasi & Kanade 1992; Costeira & Kanade 1998): a body that turns in depth,
// whose image motion no planar rigid motion explains, is still one subspace. A part's fit is
// the least-squares subspace of its points' trajectories: their mean and the principal
// directions of their scatter, whose other eigenvalues sum to its residual.
constexpr int kSubspaceDim = 3;
// Its fits are eigendecompositions of 2F × 2F scatters: at most this many frames, far more
// coordinates than the dimension fitted, keep them cheap.
constexpr int kSubspaceFrames = 32;

// Point i's coordinates at `frames`, relative to `origin`: x at 2k, y at 2k + 1.
inline Eigen::VectorXd coordinates(const Trajectories& tracks, const std::vector<int>& frames, int i, Complex origin) {
  const Eigen::Vector2d* track = tracks.track(i);
  Eigen::VectorXd y(2 * frames.size());
  for (size_t k = 0; k < frames.size(); ++k) {
    y[2 * k] = track[frames[k]].x() - origin.re;
    y[2 * k + 1] = track[frames[k]].y() - origin.im;
  }
  return y;
}

// n, Σy and Σyyᵀ (its lower triangle) of the points' coordinate vectors y.
struct SubspaceSums {
  double n = 0;
  Eigen::VectorXd sy;
  Eigen::MatrixXd qy;

  explicit SubspaceSums(size_t frames = 0)
      : sy(Eigen::VectorXd::Zero(2 * frames)), qy(Eigen::MatrixXd::Zero(2 * frames, 2 * frames)) {}
  void add_point(const Trajectories& tracks, const std::vector<int>& frames, int i, Complex origin) {
    const Eigen::VectorXd y = coordinates(tracks, frames, i, origin);
    n += 1;
    sy += y;
    qy.selfadjointView<Eigen::Lower>().rankUpdate(y);
  }
  void add(const SubspaceSums& o) {
    n += o.n;
    sy += o.sy;
    qy += o.qy;
  }
  size_t frames() const { return sy.size() / 2; }
  Eigen::MatrixXd scatter() const {
    Eigen::MatrixXd c = qy;
    c.noalias() -= sy * (sy.transpose() / n);
    return c;
  }
  double residual() const;
};

// The sum of the centred scatter's eigenvalues below its kSubspaceDim largest.
inline double subspace_residual(const SubspaceSums& s) {
  if (s.n <= kSubspaceDim + 1) return 0;  // a subspace of that dimension holds any d + 1 points
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(s.scatter(), Eigen::EigenvaluesOnly);
  const Eigen::VectorXd& values = solver.eigenvalues();  // ascending
  double sum = 0;
  for (Eigen::Index k = 0; k + kSubspaceDim < values.size(); ++k) sum += std::max(0.0, values[k]);
  return sum;
}
inline double SubspaceSums::residual() const { return subspace_residual(*this); }

// Which of several groupings explains the points best: a group's least residual over the
// dimensions d ≤ `most` its points may span (a body that only translates spans fewer, and a
// spare dimension soaks up another body's points), each dimension fitted charged what a
// fitted direction takes from pure noise of variance `variance` per coordinate: the largest
// eigenvalue of an n × D noise matrix's scatter, σ²(√n + √D)² (the Marchenko–Pastur edge). The
// scale is the measured noise; nothing here is fitted to data. `dim`, if given, is set to the d
// of the least. `values` are the scatter's eigenvalues of the n points, ascending.
inline double penalised_residual(const Eigen::VectorXd& values, double n, double variance, int most, int* dim) {
  const double edge = variance * std::pow(std::sqrt(n) + std::sqrt(static_cast<double>(values.size())), 2);
  double best = std::numeric_limits<double>::infinity();
  for (int d = 1; d <= most; ++d) {
    double sum = d * edge;
    for (Eigen::Index k = 0; k + d < values.size(); ++k) sum += std::max(0.0, values[k]);
    if (sum < best) {
      best = sum;
      if (dim) *dim = d;
    }
  }
  return best;
}

inline double penalised_residual(const SubspaceSums& s, double variance, int most = kSubspaceDim, int* dim = nullptr) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(s.scatter(), Eigen::EigenvaluesOnly);
  return penalised_residual(solver.eigenvalues(), s.n, variance, most, dim);
}

inline double union_residual(const SubspaceSums& a, const SubspaceSums& b) {
  SubspaceSums u = a;
  u.add(b);
  return u.residual();
}

inline Subspace motion_of(const SubspaceSums& s) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(s.scatter());
  return {s.sy / s.n, solver.eigenvectors().rightCols(kSubspaceDim)};
}

// The RMS over the frames of the distance between point i and its projection on the subspace.
inline double point_residual(const Trajectories& tracks, const std::vector<int>& frames, int i, const Subspace& m,
                      Complex origin) {
  return std::sqrt(squared_distance(m, coordinates(tracks, frames, i, origin)) / static_cast<double>(frames.size()));
}

// A subspace of dimension d fitted with its mean to n points in D coordinates leaves them
// (n − 1 − d)(D − d) of their nD freedoms.
inline double freedom(const SubspaceSums& s) {
  const double d = kSubspaceDim, dims = 2.0 * static_cast<double>(s.frames());
  return s.n > d + 1 ? std::sqrt(s.n * dims / ((s.n - 1 - d) * (dims - d))) : 0;
}

// The median over `points` of their residual under `fit` (a Motion or a Subspace) at `frames`.
template <class Fit>
double median_residual(const Trajectories& tracks, const std::vector<int>& frames, const std::vector<int>& points,
                       const Fit& fit, Complex origin) {
  std::vector<double> e;
  e.reserve(points.size());
  for (int i : points) e.push_back(point_residual(tracks, frames, i, fit, origin));
  return upper_median(std::move(e));
}

template <class Sums>
double excess(const Sums& a, const Sums& b, double ra, double rb) {
  if (a.n == 0 || b.n == 0) return std::numeric_limits<double>::infinity();  // no motion to compare
  const double h = a.n * b.n / (a.n + b.n);
  const double frames = static_cast<double>(a.frames());
  return std::sqrt(std::max(0.0, union_residual(a, b) - ra - rb) / (frames * h));
}

// How well one fixed point explains two parts' relative motion: a's image of a frame-0 point x
// at frame t less b's is α_t x + β_t (α_t the difference of their rotations), and a joint c
// shared from frame 0 on leaves α_t c + β_t. The ratio is the RMS of that at the least-squares
// c over the RMS of the relative motion of the two parts' own points, at the fits' frames.
// Two links on a hinge leave only their fits' noise at the joint, far below their relative
// motion; two pieces of one body, whose relative motion is their fits' noise (or an elastic
// field's deformation, smooth across the body, not a turn about one point), leave most of it
// (0.6–0.9 for halves of a link that noise alone moves apart). Infinite without relative
// turning.
inline double hinge_ratio(const RigidSums& a, const RigidSums& b) {
  const Motion ma = motion_of(a), mb = motion_of(b);
  const size_t frames = a.sy.size();
  std::vector<Complex> alpha(frames), beta(frames);
  Complex sum_ab;
  double sum_aa = 0;
  for (size_t t = 0; t < frames; ++t) {
    alpha[t] = ma.rotation[t] - mb.rotation[t];
    beta[t] = (ma.mean_y[t] - ma.rotation[t] * ma.mean_x) - (mb.mean_y[t] - mb.rotation[t] * mb.mean_x);
    sum_ab += conj(alpha[t]) * beta[t];
    sum_aa += norm(alpha[t]);
  }
  if (!(sum_aa > 0)) return std::numeric_limits<double>::infinity();
  const Complex c = Complex(0, 0) - sum_ab / sum_aa;
  const double n = a.n + b.n, q = a.qx + b.qx;
  const Complex sx = a.sx + b.sx;
  double joint = 0, motion = 0;
  for (size_t t = 0; t < frames; ++t) {
    joint += norm(alpha[t] * c + beta[t]);
    // Σ_i |α x_i + β|² over both parts' points, from their sums.
    motion += norm(alpha[t]) * q + 2 * (conj(beta[t]) * alpha[t] * sx).re + n * norm(beta[t]);
  }
  return motion > 0 ? std::sqrt(joint * n / motion) : std::numeric_limits<double>::infinity();
}

// Whether two parts that move apart by an excess d turn about one joint by more than noise
// would, where a test that reads d alone would take them for one body at d ≤ `limit` (d and
// limit in the test's units). A hinge leaves its two links one freedom a frame apart (the
// turn), where two free motions have three: the excess that noise gives the one freedom, at the
// same odds, is a √3 part of what it gives the three, so d must pass limit / √3. And one fixed
// point must explain their relative motion: hinge_ratio below kHingeRatio. Links on a hinge
// measure 0.02–0.3 (the human's torso and head at half the swing 0.08–0.15), halves of a link
// that noise alone moves apart 0.6–0.9, but an elastic field that bends a link moves its halves
// about one point too (a finger link of 41 points 0.22, a chain link of 33 points 0.24), which
// the bound stays below. Each part has kLeastHinged points or more: one of 4 that holds a point
// of the next link turns with it about their joint (a finger at spacing 7, elastic 0.5, seed 5).
constexpr double kHingeRatio = 0.15;
constexpr int kLeastHinged = 8;
inline bool hinged(const RigidSums& a, const RigidSums& b, double d, double limit) {
  return a.n >= kLeastHinged && b.n >= kLeastHinged && d > limit / std::sqrt(3.0) && hinge_ratio(a, b) < kHingeRatio;
}

// The scale of step 1's test for a pair of parts (motion.h, step 1b). The first rounds test
// d ≤ merge_scale · s. Under white tracker noise alone (independent over points and frames) two
// pieces of one body move apart by an excess of about √(1.5 / h) · w, h = n_A n_B / (n_A + n_B)
// and w the residual such noise leaves a point under a rigid fit from frame 0 (2σ, σ per
// coordinate): the union's fit has 3 freedoms a frame fewer, each taking 2σ² (the noise of
// frame 0 and of frame t), spread over h points. An elastic field, smooth across a body, does not
// average out so, and its part e of the residual stays. The second rounds test
// d ≤ merge_scale · min(s, √(e² + 1.5 w² / h)): never merging what the first test parts, but
// parting what white noise, however much of s it is, could not have moved apart so far.
struct MergeScale {
  double s = 0;
  double elastic2 = -1;  // e², px²; negative: the first rounds' test, d ≤ merge_scale · s
  double white2 = 0;     // w², px²
  bool paired() const { return elastic2 >= 0; }
  double at(double h) const { return std::min(s, std::sqrt(elastic2 + 1.5 * white2 / h)); }
};

// The parts' fits under one model, at the frames `sample`: per part its sums and residual, per
// point its residual under its own part's fit corrected for the fit's freedom (−1 for a point in
// no part, or in a part too small to leave any).
template <class Sums>
struct Fits {
  std::vector<int> sample;
  std::vector<Sums> sums;
  std::vector<double> residual, own;
};

// Each part's sums at `sample` and, unless `residual` is null, their residual (0 for a part too
// small to leave its fit any freedom).
template <class Sums>
void sum_parts(const Trajectories& tracks, const std::vector<Part>& parts, const std::vector<int>& sample,
               Complex origin, int threads, std::vector<Sums>* sums, std::vector<double>* residual) {
  const int num_parts = static_cast<int>(parts.size());
  sums->assign(num_parts, Sums());
  if (residual) residual->assign(num_parts, 0);
#pragma omp parallel for num_threads(threads) schedule(dynamic)
  for (int p = 0; p < num_parts; ++p) {
    Sums& s = (*sums)[p];
    s = Sums(sample.size());
    for (int i : parts[p].points) s.add_point(tracks, sample, i, origin);
    if (residual && freedom(s) > 0) (*residual)[p] = s.residual();
  }
}

template <class Sums>
Fits<Sums> fit_parts(const Trajectories& tracks, const PartsResult& parts, std::vector<int> sample, Complex origin,
                     int threads) {
  Fits<Sums> f;
  f.sample = std::move(sample);
  sum_parts(tracks, parts.parts, f.sample, origin, threads, &f.sums, &f.residual);
  const int num_parts = static_cast<int>(parts.parts.size());
  std::vector<decltype(motion_of(Sums()))> motions(num_parts);
#pragma omp parallel for num_threads(threads) schedule(dynamic)
  for (int p = 0; p < num_parts; ++p) {
    if (freedom(f.sums[p]) > 0) motions[p] = motion_of(f.sums[p]);
  }
  const int n = tracks.num_points();
  f.own.assign(n, -1);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int i = 0; i < n; ++i) {
    const int p = parts.part_of_point[i];
    if (p >= 0 && freedom(f.sums[p]) > 0) {
      f.own[i] = point_residual(tracks, f.sample, i, motions[p], origin) * freedom(f.sums[p]);
    }
  }
  return f;
}

// Robust fits. A part that the pyramid took across a hinge fits neither link, and one point
// that the tracker lost drags a least-squares fit by as far as it wanders: the residuals of the
// part's points then measure the hinge's turn or the wanderer, not the noise, and its motion is
// no body's. The trimmed fit starts from the least-squares one, refits the part kTrims times
// to the half of its points that fit best (the C-steps of least trimmed squares, Rousseeuw &
// Van Driessen 2006, each of which lowers the better half's sum of squares): it follows the
// body with most of the part's points. Then, reweighted, kReweights times to its points within
// `limit(e)`: an elastic body fits best in patches, and the best half alone would follow one.
// `e` holds, per point of `points`, its residual under the fit corrected for the fit's freedom,
// on entry under `motion`, the least-squares fit of all of them.
constexpr int kTrims = 3, kReweights = 2;
template <class Sums, class Limit>
auto trimmed_fit(const Trajectories& tracks, const std::vector<int>& sample, Complex origin,
                 const std::vector<int>& points, decltype(motion_of(Sums())) motion, const Limit& limit,
                 std::vector<double>* e) {
  std::vector<char> in(points.size(), 1), was = in;  // the points of the current fit
  for (int step = 0; step < kTrims + kReweights; ++step) {
    const double within = step < kTrims ? upper_median(*e) : limit(*e);
    for (size_t k = 0; k < points.size(); ++k) in[k] = (*e)[k] <= within;
    if (in == was) {  // the same points, the same fit: on to reweighting, or done
      if (step >= kTrims) break;
      step = kTrims - 1;
      continue;
    }
    Sums kept(sample.size());
    for (size_t k = 0; k < points.size(); ++k) {
      if (in[k]) kept.add_point(tracks, sample, points[k], origin);
    }
    if (freedom(kept) == 0) break;
    motion = motion_of(kept);
    for (size_t k = 0; k < points.size(); ++k) {
      (*e)[k] = point_residual(tracks, sample, points[k], motion, origin) * freedom(kept);
    }
    was.swap(in);
  }
  return motion;
}

// The fewest points whose fit under the model leaves them some freedom: 2 planar, 5 affine
// (freedom depends on the number of frames only through its being more than one; the probe has
// two, since an affine one holds a 2F × 2F scatter).
template <class Sums>
int least_fit() {
  Sums probe(2);
  probe.n = 2;
  while (freedom(probe) == 0) probe.n += 1;
  return static_cast<int>(probe.n);
}

}  // namespace armature::stage5b
