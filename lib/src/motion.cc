// Stage 5b — merging parts that one rigid motion explains, and assigning points by motion.
#include "armature/motion.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

namespace armature {
namespace {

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
Complex conj(Complex a) { return {a.re, -a.im}; }
double norm(Complex a) { return a.re * a.re + a.im * a.im; }
double abs(Complex a) { return std::sqrt(norm(a)); }

Complex complex_of(const Eigen::Vector2d& p) { return {p.x(), p.y()}; }

// The sums that a rigid fit from frame 0 to frame t needs, additive over points: for points x
// (frame 0) and y (frame t), n, Σx, Σ|x|², and per frame Σy, Σ|y|², Σ conj(x)·y. Positions are
// taken relative to `origin` (frame 0's first point) to keep the sums' cancellation small.
struct RigidSums {
  double n = 0;
  Complex sx;
  double qx = 0;
  std::vector<Complex> sy, z;
  std::vector<double> qy;

  explicit RigidSums(int frames = 0) : sy(frames), z(frames), qy(frames) {}

  void add_point(const Trajectories& tracks, int i, Complex origin) {
    const Eigen::Vector2d* track = tracks.track(i);
    const Complex x = complex_of(track[0]) - origin;
    n += 1;
    sx += x;
    qx += norm(x);
    const Complex cx = conj(x);
    for (int t = 0; t < tracks.num_frames; ++t) {
      const Complex y = complex_of(track[t]) - origin;
      sy[t] += y;
      qy[t] += norm(y);
      z[t] += cx * y;
    }
  }
  // Takes out a point added before (up to rounding).
  void remove_point(const Trajectories& tracks, int i, Complex origin) {
    const Eigen::Vector2d* track = tracks.track(i);
    const Complex x = complex_of(track[0]) - origin;
    n -= 1;
    sx = sx - x;
    qx -= norm(x);
    const Complex cx = conj(x);
    for (int t = 0; t < tracks.num_frames; ++t) {
      const Complex y = complex_of(track[t]) - origin;
      sy[t] = sy[t] - y;
      qy[t] -= norm(y);
      z[t] = z[t] - cx * y;
    }
  }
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
double union_residual(const RigidSums& a, const RigidSums& b) {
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

Motion motion_of(const RigidSums& s) {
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

// e_i(P): the RMS distance over frames between point i and P's motion of its frame-0 position.
double point_residual(const Trajectories& tracks, int i, const Motion& m, Complex origin) {
  const Eigen::Vector2d* track = tracks.track(i);
  const Complex x = complex_of(track[0]) - origin - m.mean_x;
  double sum = 0;
  for (int t = 0; t < tracks.num_frames; ++t) {
    sum += norm(m.mean_y[t] + m.rotation[t] * x - (complex_of(track[t]) - origin));
  }
  return std::sqrt(sum / tracks.num_frames);
}

double excess(const RigidSums& a, const RigidSums& b, double ra, double rb) {
  if (a.n == 0 || b.n == 0) return std::numeric_limits<double>::infinity();  // no motion to compare
  const double h = a.n * b.n / (a.n + b.n);
  const double frames = static_cast<double>(a.sy.size());
  return std::sqrt(std::max(0.0, union_residual(a, b) - ra - rb) / (frames * h));
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const size_t k = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

}  // namespace

const SettingsTable<MotionOptions>& motion_settings() {
  static const SettingsTable<MotionOptions> table = {
      member_setting("motion_groups", &MotionOptions::enabled, "", {},
                     "Merge parts that one rigid motion explains and assign each point to the "
                     "nearby part whose motion fits it (false: the pyramid's parts, as the paper)"),
      member_setting("merge_scale", &MotionOptions::merge_scale, "x noise", {0, 100, true, false},
                     "Two parts merge while their rigid motions differ by at most this many times "
                     "the measured noise (RMS px)"),
      member_setting("assign_scale", &MotionOptions::assign_scale, "x noise", {0, 100, true, false},
                     "A point farther than this many times the measured noise from every nearby "
                     "part's motion is unassigned"),
      member_setting("rigid_frames", &MotionOptions::rigid_frames, "", {},
                     "Part frames from the least-squares rigid motion of the part's points in each "
                     "frame (false: centroid of its triangles' vertices and mean triangle orientation, "
                     "as the paper)"),
  };
  return table;
}

std::string MotionOptions::validate() const { return validate_settings(motion_settings(), *this); }

MotionResult group_by_motion(const Trajectories& tracks, const Triangulation& tri,
                             const MotionOptions& options, int min_triangles, PartsResult* result,
                             int threads) {
  MotionResult out;
  std::vector<Part>& parts = result->parts;
  if (!options.enabled || parts.empty()) return out;
  const int n = tracks.num_points();
  const int frames = tracks.num_frames;
  const int num_parts = static_cast<int>(parts.size());
  const Complex origin = complex_of(tracks.at(0, 0));

  std::vector<RigidSums> sums(num_parts);
  std::vector<double> residual(num_parts);
#pragma omp parallel for num_threads(threads) schedule(dynamic)
  for (int p = 0; p < num_parts; ++p) {
    sums[p] = RigidSums(frames);
    for (int i : parts[p].points) sums[p].add_point(tracks, i, origin);
    residual[p] = parts[p].points.empty() ? 0 : sums[p].residual();
  }

  // The noise scale: the median residual of the labelled points under their own part's motion.
  std::vector<double> own(n, -1);
  {
    std::vector<Motion> motions(num_parts);
    for (int p = 0; p < num_parts; ++p) {
      if (sums[p].n > 0) motions[p] = motion_of(sums[p]);
    }
#pragma omp parallel for num_threads(threads) schedule(static)
    for (int i = 0; i < n; ++i) {
      const int p = result->part_of_point[i];
      if (p < 0) continue;
      // A fit to n points leaves 2n − 3 of their 2n coordinates' freedom per frame: without the
      // correction, small parts' fits would take in their noise and understate it.
      const double n_p = sums[p].n;
      if (n_p >= 2) own[i] = point_residual(tracks, i, motions[p], origin) * std::sqrt(2 * n_p / (2 * n_p - 3));
    }
  }
  std::vector<double> labelled;
  for (double e : own) {
    if (e >= 0) labelled.push_back(e);
  }
  // A floor far below any tracker's noise, so that exact data still has a scale.
  out.noise = std::max(median(labelled), 1e-9 * (1 + abs(origin)));

  // Parts that share a triangulation edge.
  std::set<std::pair<int, int>> adjacent;
  for (const auto& t : tri.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = result->part_of_point[t[k]], b = result->part_of_point[t[(k + 1) % 3]];
      if (a >= 0 && b >= 0 && a != b) adjacent.insert({std::min(a, b), std::max(a, b)});
    }
  }

  // 1. Merging, the least excess first.
  std::vector<int> root(num_parts);
  for (int p = 0; p < num_parts; ++p) root[p] = p;
  std::map<std::pair<int, int>, double> cost;  // between current roots, a < b
  {
    const std::vector<std::pair<int, int>> pairs(adjacent.begin(), adjacent.end());
    std::vector<double> d(pairs.size());
#pragma omp parallel for num_threads(threads) schedule(dynamic)
    for (size_t k = 0; k < pairs.size(); ++k) {
      const auto [a, b] = pairs[k];
      d[k] = excess(sums[a], sums[b], residual[a], residual[b]);
    }
    for (size_t k = 0; k < pairs.size(); ++k) cost[pairs[k]] = d[k];
  }
  const double merge_limit = options.merge_scale * out.noise;
  for (;;) {
    auto best = cost.end();
    for (auto it = cost.begin(); it != cost.end(); ++it) {
      if (best == cost.end() || it->second < best->second) best = it;
    }
    if (best == cost.end() || best->second > merge_limit) break;
    const auto [a, b] = best->first;  // b joins a
    sums[a].add(sums[b]);
    residual[a] = sums[a].residual();
    root[b] = a;
    ++out.merges;
    std::set<int> neighbours;
    for (auto it = cost.begin(); it != cost.end();) {
      const auto [u, v] = it->first;
      if (u == a || v == a || u == b || v == b) {
        const int other = (u == a || u == b) ? v : u;
        if (other != a && other != b) neighbours.insert(other);
        it = cost.erase(it);
      } else {
        ++it;
      }
    }
    // A few neighbours: one thread (a parallel region per merge would cost more than it saves).
    for (int o : neighbours) cost[{std::min(a, o), std::max(a, o)}] = excess(sums[a], sums[o], residual[a], residual[o]);
  }
  auto find = [&root](int p) {
    while (root[p] != p) p = root[p];
    return p;
  };

  // The merged parts, in the order of their lowest former id (a root is its set's lowest id).
  std::vector<int> new_id(num_parts, -1);
  std::vector<Part> merged;
  std::vector<size_t> frame_count;  // a root's own frame points: unchanged means not merged into
  for (int p = 0; p < num_parts; ++p) {
    const int r = find(p);
    if (r == p) {
      new_id[p] = static_cast<int>(merged.size());
      merged.push_back(std::move(parts[p]));
      frame_count.push_back(merged.back().frame_points.size());
      merged.back().orientation *= static_cast<double>(merged.back().triangles.size());
    } else {
      Part& into = merged[new_id[r]];
      into.orientation += static_cast<double>(parts[p].triangles.size()) * parts[p].orientation;
      into.triangles.insert(into.triangles.end(), parts[p].triangles.begin(), parts[p].triangles.end());
      into.frame_points.insert(into.frame_points.end(), parts[p].frame_points.begin(), parts[p].frame_points.end());
      into.object = std::min(into.object, parts[p].object);
      new_id[p] = new_id[r];
    }
  }
  std::vector<RigidSums> merged_sums;
  for (int p = 0; p < num_parts; ++p) {
    if (find(p) == p) merged_sums.push_back(std::move(sums[p]));
  }
  // Parts still smaller than min_triangles go; their points are assigned below like the rest.
  {
    std::vector<int> kept_id(merged.size(), -1);
    size_t kept = 0;
    for (size_t p = 0; p < merged.size(); ++p) {
      if (static_cast<int>(merged[p].triangles.size()) < min_triangles || merged_sums[p].n < 2) continue;
      kept_id[p] = static_cast<int>(kept);
      if (kept != p) {
        merged[kept] = std::move(merged[p]);
        merged_sums[kept] = std::move(merged_sums[p]);
        frame_count[kept] = frame_count[p];
      }
      ++kept;
    }
    merged.resize(kept);
    merged_sums.resize(kept);
    for (int& id : new_id) id = id >= 0 ? kept_id[id] : -1;
  }
  const int num_merged = static_cast<int>(merged.size());
  std::vector<Motion> motions(num_merged);
#pragma omp parallel for num_threads(threads) schedule(dynamic)
  for (int p = 0; p < num_merged; ++p) {
    Part& part = merged[p];
    part.orientation /= static_cast<double>(part.triangles.size());
    std::sort(part.triangles.begin(), part.triangles.end());
    std::sort(part.frame_points.begin(), part.frame_points.end());
    part.frame_points.erase(std::unique(part.frame_points.begin(), part.frame_points.end()), part.frame_points.end());
    // (With rigid_frames, step 3 replaces the frames.)
    if (!options.rigid_frames && (part.centroid.empty() || part.frame_points.size() != frame_count[p])) {
      part.centroid = mean_track(tracks, part.frame_points);
    }
    motions[p] = motion_of(merged_sums[p]);
  }

  // 2. Assignment: the best-fitting part among the point's own and its Delaunay neighbours',
  // repeated from the points assigned so far until no point changes, so that a point whose
  // neighbours had no part (their triangles were too few) is still reached.
  std::vector<std::vector<int>> neighbours(n);
  for (const auto& t : tri.triangles) {
    for (int k = 0; k < 3; ++k) {
      for (int m = 1; m < 3; ++m) neighbours[t[k]].push_back(t[(k + m) % 3]);
    }
  }
  std::vector<int> label(n, -1);
  for (int i = 0; i < n; ++i) {
    const int p = result->part_of_point[i];
    label[i] = p >= 0 ? new_id[p] : -1;
  }
  const std::vector<int> merged_label = label;
  const double assign_limit = options.assign_scale * out.noise;
  // Motions do not change while points are assigned: each (point, part) residual is computed once.
  std::vector<std::vector<std::pair<int, double>>> known(n);
  for (int pass = 0; pass < 64; ++pass) {  // a bound, should labels ever cycle
    std::vector<int> next = label;
#pragma omp parallel for num_threads(threads) schedule(dynamic, 64)
    for (int i = 0; i < n; ++i) {
      std::vector<int> c;
      if (label[i] >= 0) c.push_back(label[i]);
      for (int j : neighbours[i]) {
        if (label[j] >= 0) c.push_back(label[j]);
      }
      std::sort(c.begin(), c.end());
      c.erase(std::unique(c.begin(), c.end()), c.end());
      int best_part = -1;
      double best = std::numeric_limits<double>::infinity();
      for (int p : c) {
        auto at = std::find_if(known[i].begin(), known[i].end(), [p](const auto& k) { return k.first == p; });
        if (at == known[i].end()) {
          known[i].push_back({p, point_residual(tracks, i, motions[p], origin)});
          at = known[i].end() - 1;
        }
        if (at->second < best) {  // ties: the lower part id
          best = at->second;
          best_part = p;
        }
      }
      next[i] = best <= assign_limit ? best_part : -1;
    }
    if (next == label) break;
    label.swap(next);
  }

  // Parts left without points go; ids follow the merged order. With rigid_frames, each kept
  // part's sums follow its points: the moved points are taken out and put in.
  std::vector<std::vector<int>> points(num_merged);
  for (int i = 0; i < n; ++i) {
    if (label[i] >= 0) points[label[i]].push_back(i);
  }
  if (options.rigid_frames) {
    for (int i = 0; i < n; ++i) {
      if (label[i] == merged_label[i]) continue;
      if (merged_label[i] >= 0) merged_sums[merged_label[i]].remove_point(tracks, i, origin);
      if (label[i] >= 0) merged_sums[label[i]].add_point(tracks, i, origin);
    }
  }
  parts.clear();
  std::vector<RigidSums> final_sums;
  std::vector<int> final_id(num_merged, -1);
  for (int p = 0; p < num_merged; ++p) {
    if (points[p].empty()) continue;
    final_id[p] = static_cast<int>(parts.size());
    merged[p].points = std::move(points[p]);
    parts.push_back(std::move(merged[p]));
    final_sums.push_back(std::move(merged_sums[p]));
  }
  result->unassigned.clear();
  for (int i = 0; i < n; ++i) {
    result->part_of_point[i] = label[i] >= 0 ? final_id[label[i]] : -1;
    if (label[i] < 0) result->unassigned.push_back(i);
  }

  // 3. Frames: each part's least-squares rigid motion of its own points (which are those within
  // assign_scale · s of it: a point that fits badly is no longer there to drag it).
  if (!options.rigid_frames) return out;
  const int num_final = static_cast<int>(parts.size());
#pragma omp parallel for num_threads(threads) schedule(dynamic)
  for (int p = 0; p < num_final; ++p) {
    Part& part = parts[p];
    const Motion m = motion_of(final_sums[p]);
    part.frame_points = part.points;
    part.centroid.resize(frames);
    for (int t = 0; t < frames; ++t) {
      part.centroid[t] = Eigen::Vector2d(m.mean_y[t].re + origin.re, m.mean_y[t].im + origin.im);
    }
    // The angle unwrapped from frame to frame, 0 at frame 0.
    double angle = 0;
    Complex previous(1, 0);
    for (int t = 0; t < frames; ++t) {
      const Complex step = m.rotation[t] * conj(previous);
      angle += std::atan2(step.im, step.re);
      previous = m.rotation[t];
      part.orientation[t] = angle;
    }
  }
  return out;
}

}  // namespace armature
