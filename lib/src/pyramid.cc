// Stage 4 — Borůvka contraction of the dual graph into an irregular graph pyramid.
#include "armature/pyramid.h"

#include "disjoint_sets.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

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
  double weight(const PyramidVertex&, const PyramidVertex&, double least_parallel) const override {
    return least_parallel;
  }
  bool contract(const PyramidVertex& a, const PyramidVertex& b, double w) const override {
    return contrast_test(a, b, w, alpha_);
  }

 private:
  double alpha_;
};

class PartSignalRule : public MergeRule {
 public:
  explicit PartSignalRule(double alpha) : alpha_(alpha) {}
  double weight(const PyramidVertex& a, const PyramidVertex& b, double) const override {
    return dissimilarity(a.signal, b.signal);
  }
  bool contract(const PyramidVertex& a, const PyramidVertex& b, double w) const override {
    return contrast_test(a, b, w, alpha_);
  }

 private:
  double alpha_;
};

// Edges of the next level: one per pair of distinct parents, keeping the least parallel weight
// before the rule turns it into the new edge's weight.
std::vector<PyramidEdge> contract_edges(const std::vector<PyramidEdge>& edges,
                                        const std::vector<int>& parent,
                                        const std::vector<PyramidVertex>& next_vertices,
                                        const MergeRule& rule) {
  std::map<std::pair<int, int>, double> least;
  for (const PyramidEdge& e : edges) {
    int a = parent[e.u], b = parent[e.v];
    if (a == b) continue;  // self-loop
    if (b < a) std::swap(a, b);
    auto [it, inserted] = least.emplace(std::make_pair(a, b), e.weight);
    if (!inserted) it->second = std::min(it->second, e.weight);
  }
  std::vector<PyramidEdge> out;
  out.reserve(least.size());
  for (const auto& [key, w] : least) {
    out.push_back({key.first, key.second,
                   rule.weight(next_vertices[key.first], next_vertices[key.second], w)});
  }
  return out;
}

}  // namespace

std::string to_string(MergeCriterion criterion) {
  return criterion == MergeCriterion::kMstContrast ? "mst" : "part-signal";
}

MergeCriterion parse_merge_criterion(const std::string& name) {
  if (name == "mst") return MergeCriterion::kMstContrast;
  if (name == "part-signal") return MergeCriterion::kPartSignal;
  throw Error("pyramid.criterion must be \"mst\" or \"part-signal\", got \"" + name + "\"");
}

std::string PyramidOptions::validate() const {
  if (!(alpha > 0) || !std::isfinite(alpha)) {
    return "pyramid.alpha (α) must be a finite number > 0 (radians × triangles), got " +
           std::to_string(alpha);
  }
  return {};
}

std::unique_ptr<MergeRule> make_merge_rule(const PyramidOptions& options) {
  if (options.criterion == MergeCriterion::kPartSignal) {
    return std::make_unique<PartSignalRule>(options.alpha);
  }
  return std::make_unique<MstContrastRule>(options.alpha);
}

PyramidInput dual_graph(const Triangulation& tri, const FilterResult& filter,
                        const Signals& triangle_signals) {
  PyramidInput in;
  std::vector<int> vertex_of(tri.num_triangles(), -1);
  for (int r = 0; r < tri.num_triangles(); ++r) {
    if (!filter.relevant[r]) continue;
    vertex_of[r] = static_cast<int>(in.triangle_ids.size());
    in.triangle_ids.push_back(r);
  }
  in.signals.resize(triangle_signals.rows(), static_cast<Eigen::Index>(in.triangle_ids.size()));
  for (size_t v = 0; v < in.triangle_ids.size(); ++v) {
    in.signals.col(v) = triangle_signals.col(in.triangle_ids[v]);
  }
  for (const auto& owners : tri.edge_triangles) {
    if (owners[1] < 0) continue;
    const int a = vertex_of[owners[0]], b = vertex_of[owners[1]];
    if (a >= 0 && b >= 0) in.adjacency.push_back({std::min(a, b), std::max(a, b)});
  }
  return in;
}

Pyramid build_pyramid(const PyramidInput& input, const PyramidOptions& options) {
  return build_pyramid(input, *make_merge_rule(options));
}

Pyramid build_pyramid(const PyramidInput& input, const MergeRule& rule) {
  const int n = static_cast<int>(input.triangle_ids.size());
  Pyramid pyramid;
  PyramidLevel base;
  base.vertices.resize(n);
  for (int v = 0; v < n; ++v) {
    base.vertices[v].receptive_field = {input.triangle_ids[v]};
    base.vertices[v].signal = input.signals.col(v);
  }
  std::vector<std::array<int, 2>> adjacency = input.adjacency;
  for (auto& uv : adjacency) {
    if (uv[0] == uv[1] || uv[0] < 0 || uv[1] < 0 || uv[0] >= n || uv[1] >= n) {
      throw Error("build_pyramid: adjacency (" + std::to_string(uv[0]) + ", " +
                  std::to_string(uv[1]) + ") does not join two base vertices of " +
                  std::to_string(n));
    }
    if (uv[1] < uv[0]) std::swap(uv[0], uv[1]);
  }
  std::sort(adjacency.begin(), adjacency.end());
  adjacency.erase(std::unique(adjacency.begin(), adjacency.end()), adjacency.end());
  for (const auto& [u, v] : adjacency) {
    const PyramidVertex& a = base.vertices[u];
    const PyramidVertex& b = base.vertices[v];
    base.edges.push_back({u, v, rule.weight(a, b, dissimilarity(a.signal, b.signal))});
  }
  pyramid.levels.push_back(std::move(base));

  for (;;) {
    PyramidLevel& level = pyramid.levels.back();
    const int num_vertices = static_cast<int>(level.vertices.size());
    const int num_edges = static_cast<int>(level.edges.size());

    // 1. Every vertex picks its lightest incident edge; (weight, index) orders them totally, so
    //    the picked edges form a forest.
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
    // 2. The picked edges that pass the rule's test are contracted.
    std::vector<bool> contracted(num_edges, false);
    for (int e : lightest) {
      if (e < 0 || contracted[e]) continue;
      const PyramidEdge& edge = level.edges[e];
      contracted[e] = rule.contract(level.vertices[edge.u], level.vertices[edge.v], edge.weight);
    }
    for (int e = 0; e < num_edges; ++e) {
      if (contracted[e]) level.kernel_edges.push_back(e);
    }
    if (level.kernel_edges.empty()) break;

    // 3. Contraction kernels; the lowest vertex of each survives.
    DisjointSets kernels(num_vertices);
    for (int e : level.kernel_edges) kernels.unite(level.edges[e].u, level.edges[e].v);
    level.parent.assign(num_vertices, -1);
    level.survivor.assign(num_vertices, false);
    std::vector<PyramidVertex> next;
    for (int v = 0; v < num_vertices; ++v) {
      if (kernels.find(v) != v) continue;
      level.survivor[v] = true;
      level.parent[v] = static_cast<int>(next.size());
      next.emplace_back();
    }
    for (int v = 0; v < num_vertices; ++v) level.parent[v] = level.parent[kernels.find(v)];

    const Eigen::Index frames = level.vertices.empty() ? 0 : level.vertices[0].signal.size();
    for (auto& p : next) p.signal = Eigen::VectorXd::Zero(frames);
    for (int v = 0; v < num_vertices; ++v) {
      PyramidVertex& p = next[level.parent[v]];
      const PyramidVertex& child = level.vertices[v];
      p.receptive_field.insert(p.receptive_field.end(), child.receptive_field.begin(),
                               child.receptive_field.end());
      p.internal = std::max(p.internal, child.internal);
      p.signal += child.size() * child.signal;
    }
    for (int e : level.kernel_edges) {
      PyramidVertex& p = next[level.parent[level.edges[e].u]];
      p.internal = std::max(p.internal, level.edges[e].weight);
    }
    for (auto& p : next) {
      std::sort(p.receptive_field.begin(), p.receptive_field.end());
      p.signal /= static_cast<double>(p.size());
    }

    // 4. Parallel edges become one, self-loops go.
    PyramidLevel up;
    up.edges = contract_edges(level.edges, level.parent, next, rule);
    up.vertices = std::move(next);
    pyramid.levels.push_back(std::move(up));  // invalidates `level`
  }
  return pyramid;
}

}  // namespace armature
