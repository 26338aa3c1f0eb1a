// Stage 4 — Borůvka contraction of the dual graph into an irregular graph pyramid.
#include "armature/pyramid.h"

#include "armature/disjoint_sets.h"
#include "buckets.h"
#include "parallel.h"
#include "kernels/simd.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <utility>

namespace armature {
namespace {

// Felzenszwalb–Huttenlocher: w ≤ min(Int(C1) + α/|C1|, Int(C2) + α/|C2|).
bool contrast_test(const PyramidVertex& a, const PyramidVertex& b, double w, double alpha) {
  const double p_int = std::min(a.internal + alpha / a.size(), b.internal + alpha / b.size());
  return w <= p_int;
}

class MstContrastRule : public MergeRule {
 public:
  explicit MstContrastRule(double alpha) : alpha_(alpha) {}
  double weight(const PyramidLevel&, int, int, double least_parallel) const override {
    return least_parallel;
  }
  bool contract(const PyramidLevel& level, int a, int b, double w) const override {
    return contrast_test(level.vertices[a], level.vertices[b], w, alpha_);
  }

 private:
  double alpha_;
};

class ThresholdRule : public MergeRule {
 public:
  explicit ThresholdRule(double threshold) : threshold_(threshold) {}
  double weight(const PyramidLevel&, int, int, double least_parallel) const override { return least_parallel; }
  bool contract(const PyramidLevel&, int, int, double w) const override { return w <= threshold_; }

 private:
  double threshold_;
};

class PartSignalRule : public MergeRule {
 public:
  explicit PartSignalRule(double alpha) : alpha_(alpha) {}
  double weight(const PyramidLevel& level, int a, int b, double least_parallel) const override {
    // Two single triangles carry their own signals, joined by one base edge of weight Δ(r1, r2):
    // that is the dissimilarity of their signals already (on G_0, every edge).
    if (level.vertices[a].size() == 1 && level.vertices[b].size() == 1) return least_parallel;
    return dissimilarity(level.signal(a), level.signal(b));
  }
  bool contract(const PyramidLevel& level, int a, int b, double w) const override {
    return contrast_test(level.vertices[a], level.vertices[b], w, alpha_);
  }

 private:
  double alpha_;
};

// An unordered pair of vertices as one 64-bit key, the lower one above: sorted keys order the
// pairs by (lower, higher), and equal keys are the same pair.
uint64_t pair_key(int a, int b) {
  const auto x = static_cast<uint32_t>(a), y = static_cast<uint32_t>(b);
  return uint64_t{std::min(x, y)} << 32 | std::max(x, y);
}

PyramidEdge edge_of(uint64_t key, double weight) {
  return {static_cast<int>(key >> 32), static_cast<int>(key & 0xffffffffu), weight};
}

// The edges in breadth-first order of their vertices, to compute their weights in: consecutive
// edges then read the signals of nearby vertices, which are still in cache, and each thread's
// share of the order is a compact region. Only the order of work, never a result, follows it.
std::vector<int> breadth_first_order(int num_vertices, const std::vector<PyramidEdge>& edges) {
  const Buckets incidence = counting_sort(num_vertices, [&edges](auto put) {
    for (int k = 0; k < static_cast<int>(edges.size()); ++k) {
      put(edges[k].u, k);
      put(edges[k].v, k);
    }
  });
  const std::vector<int>& start = incidence.first;
  const std::vector<int>& incident = incidence.items;
  std::vector<int> order, queue;
  order.reserve(edges.size());
  queue.reserve(num_vertices);
  std::vector<bool> seen(num_vertices, false), listed(edges.size(), false);
  for (int root = 0; root < num_vertices; ++root) {
    if (seen[root]) continue;
    seen[root] = true;
    queue.push_back(root);
    for (size_t head = queue.size() - 1; head < queue.size(); ++head) {
      const int v = queue[head];
      for (int i = start[v]; i < start[v + 1]; ++i) {
        const int k = incident[i];
        if (!listed[k]) {
          listed[k] = true;
          order.push_back(k);
        }
        const int w = edges[k].u == v ? edges[k].v : edges[k].u;
        if (!seen[w]) {
          seen[w] = true;
          queue.push_back(w);
        }
      }
    }
  }
  return order;
}

// Edges of the next level: one per pair of distinct parents, keeping the least parallel weight
// before the rule turns it into the new edge's weight.
std::vector<PyramidEdge> contract_edges(const std::vector<PyramidEdge>& edges,
                                        const std::vector<int>& parent, const PyramidLevel& next,
                                        const MergeRule& rule, int threads) {
  // (pair key, weight) sorted: the first of each run of parallel edges has the least weight.
  std::vector<std::pair<uint64_t, double>> keyed;
  keyed.reserve(edges.size());
  for (const PyramidEdge& e : edges) {
    const int a = parent[e.u], b = parent[e.v];
    if (a != b) keyed.push_back({pair_key(a, b), e.weight});  // self-loops go
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<PyramidEdge> out;
  out.reserve(keyed.size());
  for (size_t k = 0; k < keyed.size(); ++k) {
    if (k > 0 && keyed[k].first == keyed[k - 1].first) continue;
    out.push_back(edge_of(keyed[k].first, keyed[k].second));
  }
  const std::vector<int> order = breadth_first_order(static_cast<int>(next.vertices.size()), out);
  const int n = static_cast<int>(out.size());
  // A rule may read the two signals of each edge.
#pragma omp parallel for num_threads(threads_for(int64_t{n} * next.signals.rows(), threads)) schedule(static)
  for (int i = 0; i < n; ++i) {
    PyramidEdge& e = out[order[i]];
    e.weight = rule.weight(next, e.u, e.v, e.weight);
  }
  return out;
}

}  // namespace

std::string to_string(MergeCriterion criterion) {
  return criterion == MergeCriterion::kMstContrast ? "mst"
         : criterion == MergeCriterion::kPartSignal ? "part-signal"
                                                    : "threshold";
}

const SettingsTable<PyramidOptions>& pyramid_settings() {
  static const SettingsTable<PyramidOptions> table = {
      choice_setting("criterion", &PyramidOptions::criterion,
                     {to_string(MergeCriterion::kMstContrast), to_string(MergeCriterion::kPartSignal),
                      to_string(MergeCriterion::kThreshold)},
                     "Pyramid merge criterion: mst (an edge weighs as the least triangle "
                     "dissimilarity between two parts), part-signal (max_t |O_P1 - O_P2| of "
                     "the part signals) or threshold (the paper's baseline: parts are the "
                     "components of triangle pairs whose dissimilarity is at most --threshold)"),
      member_setting("alpha", &PyramidOptions::alpha, "rad x triangles", {0, INFINITY, true, true},
                     "alpha: contrast term of the merge test w <= min(Int(C) + alpha/|C|) over "
                     "both parts"),
      member_setting("threshold", &PyramidOptions::threshold, "rad", {0, M_PI, true, false},
                     "The global threshold of criterion threshold on the triangles' orientation "
                     "dissimilarity"),
  };
  return table;
}

std::string PyramidOptions::validate() const { return validate_settings(pyramid_settings(), *this); }

std::unique_ptr<MergeRule> make_merge_rule(const PyramidOptions& options) {
  if (options.criterion == MergeCriterion::kPartSignal) {
    return std::make_unique<PartSignalRule>(options.alpha);
  }
  if (options.criterion == MergeCriterion::kThreshold) return std::make_unique<ThresholdRule>(options.threshold);
  return std::make_unique<MstContrastRule>(options.alpha);
}

DualGraph dual_graph(const Triangulation& tri, const FilterResult& filter) {
  DualGraph g;
  std::vector<int> vertex_of(tri.num_triangles(), -1);
  for (int r = 0; r < tri.num_triangles(); ++r) {
    if (!filter.relevant[r]) continue;
    vertex_of[r] = static_cast<int>(g.triangle_ids.size());
    g.triangle_ids.push_back(r);
  }
  for (const auto& owners : tri.edge_triangles) {
    if (owners[1] < 0) continue;
    const int a = vertex_of[owners[0]], b = vertex_of[owners[1]];
    if (a >= 0 && b >= 0) g.adjacency.push_back({std::min(a, b), std::max(a, b)});
  }
  return g;
}

PyramidInput pyramid_input(DualGraph graph, TriangleSignals signals) {
  return {std::move(graph.triangle_ids), std::move(signals.signals), std::move(graph.adjacency),
          std::move(signals.dissimilarity)};
}

Pyramid build_pyramid(PyramidInput input, const PyramidOptions& options, int threads, bool keep_level_signals) {
  return build_pyramid(std::move(input), *make_merge_rule(options), threads, keep_level_signals);
}

namespace {

// G_0: a vertex per triangle, an edge per distinct adjacent pair weighted by the rule from its Δ.
PyramidLevel base_level(PyramidInput input, const MergeRule& rule, int threads) {
  const int n = static_cast<int>(input.triangle_ids.size());
  PyramidLevel base;
  base.vertices.resize(n);
  for (int v = 0; v < n; ++v) base.vertices[v].receptive_field = {input.triangle_ids[v]};
  if (input.signals.cols() != n) {
    throw Error("build_pyramid: " + std::to_string(input.signals.cols()) + " signals for " +
                std::to_string(n) + " base vertices");
  }
  base.signals = std::move(input.signals);
  if (input.dissimilarity.size() != input.adjacency.size()) {
    throw Error("build_pyramid: " + std::to_string(input.dissimilarity.size()) +
                " dissimilarities for " + std::to_string(input.adjacency.size()) + " adjacent pairs");
  }
  // (pair key, index into the input) sorted: a pair given twice is one edge.
  std::vector<std::pair<uint64_t, int>> keyed;
  keyed.reserve(input.adjacency.size());
  for (size_t k = 0; k < input.adjacency.size(); ++k) {
    const auto& uv = input.adjacency[k];
    if (uv[0] == uv[1] || uv[0] < 0 || uv[1] < 0 || uv[0] >= n || uv[1] >= n) {
      throw Error("build_pyramid: adjacency (" + std::to_string(uv[0]) + ", " +
                  std::to_string(uv[1]) + ") does not join two base vertices of " +
                  std::to_string(n));
    }
    keyed.push_back({pair_key(uv[0], uv[1]), static_cast<int>(k)});
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<int> source;  // per base edge: its index into the input
  for (size_t k = 0; k < keyed.size(); ++k) {
    if (k > 0 && keyed[k].first == keyed[k - 1].first) continue;
    base.edges.push_back(edge_of(keyed[k].first, 0));
    source.push_back(keyed[k].second);
  }
  const int num_edges = static_cast<int>(base.edges.size());
#pragma omp parallel for num_threads(threads_for(num_edges, threads)) schedule(static)
  for (int i = 0; i < num_edges; ++i) {
    PyramidEdge& e = base.edges[i];
    e.weight = rule.weight(base, e.u, e.v, input.dissimilarity[source[i]]);
  }
  return base;
}

// Steps 1 and 2: the picked edges that the rule contracts, into level.kernel_edges.
void select_kernel_edges(PyramidLevel& level, const MergeRule& rule) {
  const int num_vertices = static_cast<int>(level.vertices.size());
  const int num_edges = static_cast<int>(level.edges.size());
  // Every vertex picks its lightest incident edge; (weight, index) orders them totally, so the
  // picked edges form a forest.
  std::vector<int> lightest(num_vertices, -1);
  auto lighter = [&](int e, int f) {
    return f < 0 || level.edges[e].weight < level.edges[f].weight ||
           (level.edges[e].weight == level.edges[f].weight && e < f);
  };
  for (int e = 0; e < num_edges; ++e) {
    for (int v : {level.edges[e].u, level.edges[e].v}) {
      if (lighter(e, lightest[v])) lightest[v] = e;
    }
  }
  std::vector<bool> contracted(num_edges, false);
  for (int e : lightest) {
    if (e < 0 || contracted[e]) continue;
    const PyramidEdge& edge = level.edges[e];
    contracted[e] = rule.contract(level, edge.u, edge.v, edge.weight);
  }
  for (int e = 0; e < num_edges; ++e) {
    if (contracted[e]) level.kernel_edges.push_back(e);
  }
}


// Step 3: the contraction kernels of level's kernel edges, their survivors (the lowest vertex of
// each), and the next level's vertices with their receptive fields, Int and carried signals.
// In place, the next level's signals are written over the level's, which it takes.
PyramidLevel contract_level(PyramidLevel& level, int num_triangles, int threads, bool in_place) {
  const int num_vertices = static_cast<int>(level.vertices.size());
  DisjointSets kernels(num_vertices);
  for (int e : level.kernel_edges) kernels.unite(level.edges[e].u, level.edges[e].v);
  level.parent.assign(num_vertices, -1);
  level.survivor.assign(num_vertices, false);
  PyramidLevel up;
  std::vector<PyramidVertex>& next = up.vertices;
  for (int v = 0; v < num_vertices; ++v) {
    if (kernels.find(v) != v) continue;
    level.survivor[v] = true;
    level.parent[v] = static_cast<int>(next.size());
    next.emplace_back();
  }
  for (int v = 0; v < num_vertices; ++v) level.parent[v] = level.parent[kernels.find(v)];

  // The members of each kernel, in vertex order, so that every new vertex is summed the same way
  // whatever the number of threads: members[first[p] .. first[p + 1]) are p's children.
  const int num_next = static_cast<int>(next.size());
  const Buckets kernel = counting_sort(num_next, [&level, num_vertices](auto put) {
    for (int v = 0; v < num_vertices; ++v) put(level.parent[v], v);
  });
  const std::vector<int>& first = kernel.first;
  const std::vector<int>& members = kernel.items;
  std::vector<int> field_size(num_next, 0);
  for (int v = 0; v < num_vertices; ++v) field_size[level.parent[v]] += level.vertices[v].size();
  // Each triangle is copied into its vertex's field once per level.
#pragma omp parallel for num_threads(threads_for(num_triangles, threads)) schedule(dynamic, 16)
  for (int p = 0; p < num_next; ++p) {
    PyramidVertex& vertex = next[p];
    vertex.receptive_field.reserve(field_size[p]);
    for (int i = first[p]; i < first[p + 1]; ++i) {
      const PyramidVertex& child = level.vertices[members[i]];
      vertex.receptive_field.insert(vertex.receptive_field.end(), child.receptive_field.begin(),
                                    child.receptive_field.end());
      vertex.internal = std::max(vertex.internal, child.internal);
    }
    // A vertex that did not merge keeps its field, which is sorted already.
    if (first[p + 1] - first[p] > 1) std::sort(vertex.receptive_field.begin(), vertex.receptive_field.end());
  }
  // The carried signals: each child's signal weighted into its parent's column (the last child
  // divides it by the parent's size), the children taken in vertex order — the order of
  // `members`, so the sums do not depend on the threads — which reads the level's signals front
  // to back. Each thread makes a range of parents; as parents are numbered by their lowest
  // child, it reads mostly its own part of the signals.
  const int frames = static_cast<int>(level.signals.rows());
  if (in_place) {
    // Parent p is numbered by its lowest child, so each of its children is p or after it, and
    // column p, unless p is its own first child, is a child of a parent before p: taken in
    // ascending order, no parent reads a column an earlier one wrote. Each thread takes them all
    // over its own frames (in eights, a cache line of doubles), with the same terms as below,
    // hence the same sums. The matrix then shrinks where it lies, so that two levels' signals,
    // on dense tracks the largest data, are never held at once.
#pragma omp parallel num_threads(threads_for(int64_t{num_vertices} * frames, threads))
    {
      const int share = omp_get_thread_num(), shares = omp_get_num_threads(), eights = (frames + 7) / 8;
      const int t0 = std::min(frames, 8 * (eights * share / shares));
      const int t1 = std::min(frames, 8 * (eights * (share + 1) / shares));
      for (int p = 0; p < num_next && t0 < t1; ++p) {
        for (int i = first[p]; i < first[p + 1]; ++i) {
          const int v = members[i];
          simd::mean_term(i == first[p], i + 1 == first[p + 1], level.vertices[v].size(),
                          level.signals.col(v).data() + t0, static_cast<double>(next[p].size()), t1 - t0,
                          level.signals.col(p).data() + t0);
        }
      }
    }
    level.signals.conservativeResize(frames, num_next);
    up.signals = std::move(level.signals);
    level.signals = Signals();
  } else {
    up.signals.resize(frames, num_next);
#pragma omp parallel num_threads(threads_for(int64_t{num_vertices} * frames, threads))
    {
      const int share = omp_get_thread_num(), shares = omp_get_num_threads();
      const int begin = static_cast<int>(static_cast<int64_t>(num_next) * share / shares);
      const int end = static_cast<int>(static_cast<int64_t>(num_next) * (share + 1) / shares);
      const int lowest = begin < end ? members[first[begin]] : num_vertices;
      for (int v = lowest; v < num_vertices; ++v) {
        const int p = level.parent[v];
        if (p < begin || p >= end) continue;
        simd::mean_term(v == members[first[p]], v == members[first[p + 1] - 1],
                        level.vertices[v].size(), level.signals.col(v).data(),
                        static_cast<double>(next[p].size()), frames, up.signals.col(p).data());
      }
    }
  }
  for (int e : level.kernel_edges) {
    PyramidVertex& p = next[level.parent[level.edges[e].u]];
    p.internal = std::max(p.internal, level.edges[e].weight);
  }
  return up;
}

}  // namespace

Pyramid build_pyramid(PyramidInput input, const MergeRule& rule, int threads, bool keep_level_signals) {
  const int num_triangles = static_cast<int>(input.triangle_ids.size());
  Pyramid pyramid;
  pyramid.levels.push_back(base_level(std::move(input), rule, threads));
  for (;;) {
    PyramidLevel& level = pyramid.levels.back();
    select_kernel_edges(level, rule);
    if (level.kernel_edges.empty()) break;
    // Without keep_level_signals the level's signals are carried up in place: the next level
    // reads only its own.
    PyramidLevel up = contract_level(level, num_triangles, threads, !keep_level_signals);
    // Step 4: parallel edges become one, self-loops go.
    up.edges = contract_edges(level.edges, level.parent, up, rule, threads);
    pyramid.levels.push_back(std::move(up));  // invalidates `level`
  }
  return pyramid;
}

}  // namespace armature
