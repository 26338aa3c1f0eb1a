// Stage 4 — grouping relevant triangles into rigid parts in an irregular graph pyramid
// (paper Sec. 2 and 3, building on its reference [4]).
//
// The base level G_0 is the dual graph of the relevant triangles: a vertex per triangle r with
// its orientation signal O_r(t), an edge between two triangles that share a triangle edge,
// weighted by Δ(r1, r2) = max_t |O_r1(t) − O_r2(t)|.
//
// G_{k+1} is made from G_k by one Borůvka step of the minimum-spanning-tree pyramid (Haxhimusa &
// Kropatsch), with the contrast test of Felzenszwalb & Huttenlocher:
//   1. every vertex picks its lightest incident edge (ties: the lower edge index);
//   2. a picked edge between C1 and C2 of weight w is contracted iff w ≤ PInt(C1, C2), where
//        PInt(C1, C2) = min(Int(C1) + α/|C1|, Int(C2) + α/|C2|),
//      Int(C) is the largest weight contracted into C so far (0 for one triangle) and |C| the
//      number of base triangles in C's receptive field;
//   3. the trees of contracted edges are the contraction kernels; the kernel's vertex of lowest
//      index survives and carries the union of the receptive fields, Int, and the part signal
//      O_P(t) = mean of O_r(t) over the receptive field;
//   4. parallel edges are replaced by one edge, self-loops are removed.
// Building stops at the first level that contracts nothing; its vertices are the rigid parts.
//
// The paper leaves [4]'s exact criterion out. What differs between criteria is the weight of an
// edge above the base: a MergeRule says it and decides contraction. Two rules are built in:
//   kMstContrast — the weight of a new edge is the least weight among the edges it replaces
//                  (Ext(C1, C2), the lightest base edge between the two receptive fields);
//   kPartSignal  — the weight of a new edge is max_t |O_P1(t) − O_P2(t)| of the two carried part
//                  signals, so that parts compare as wholes rather than by their closest triangles.
// Both contract with the test in step 2. A third is the paper's first baseline (Fig. 4, "a global
// threshold"), not a contrast test:
//   kThreshold   — weights as kMstContrast, contracted iff w ≤ threshold: the top level is the
//                  connected components of the base edges with Δ(r1, r2) ≤ threshold.
#pragma once

#include "armature/filter.h"
#include "armature/orientation.h"
#include "armature/settings.h"
#include "armature/triangulate.h"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace armature {

enum class MergeCriterion { kMstContrast, kPartSignal, kThreshold };

// "mst", "part-signal" or "threshold", the criterion's name in settings.
std::string to_string(MergeCriterion criterion);

struct PyramidOptions {
  // The default compares part signals: in results/sweep_noise.md it beats kMstContrast (the
  // paper-faithful setting, ExtractOptions::paper()) on every scene at low noise, mostly by not
  // chaining through the triangles that bridge a joint.
  MergeCriterion criterion = MergeCriterion::kPartSignal;
  // α of the contrast test, radians × triangles: a component of |C| triangles accepts an edge up
  // to α/|C| heavier than its internal weight Int(C). Not given by the paper; 1 with
  // kMstContrast (paper()). The default is small because stage 5b (motion.h) merges what the
  // pyramid splits by rigid motion, on a scale from the data: the pyramid only has to keep
  // bodies apart, and a larger α chains links whose relative turn is small (amplitude 0.5 in
  // results/sweep_robustness.md: 8.0 % misclassified at α = 0.5, 4.8 % at 0.35, 3.4 % at 0.3),
  // while a smaller one makes many more levels (BM_Extract 2.3x at 0.2). Range (0, ∞).
  double alpha = 0.35;
  // kThreshold's global threshold on Δ(r1, r2), radians; Fig. 4 shows 0.25 and 0.6. Range (0, π].
  double threshold = 0.25;

  std::string validate() const;
};

// criterion, alpha, threshold.
const SettingsTable<PyramidOptions>& pyramid_settings();

struct PyramidVertex {
  std::vector<int> receptive_field;  // triangle ids of the base level, ascending
  double internal = 0;               // Int(C), radians
  int size() const { return static_cast<int>(receptive_field.size()); }
};

struct PyramidEdge {
  int u = 0, v = 0;  // vertex indices of the same level, u < v
  double weight = 0;
};

struct PyramidLevel {
  std::vector<PyramidVertex> vertices;
  // F × V: column v is vertex v's part signal O_P(t), the mean of O_r over its receptive field
  // (radians). One matrix per level keeps a level's signals together; G_0's are the input's.
  Signals signals;
  std::vector<PyramidEdge> edges;  // sorted by (u, v)
  Eigen::Ref<const Eigen::VectorXd> signal(int v) const { return signals.col(v); }
  // The contraction into the next level; empty on the top level.
  std::vector<int> parent;        // per vertex: the vertex of the next level it belongs to
  std::vector<bool> survivor;     // per vertex: it is its contraction kernel's surviving vertex
  std::vector<int> kernel_edges;  // indices into `edges` of the contracted edges, ascending
};

struct Pyramid {
  std::vector<PyramidLevel> levels;  // G_0 .. G_n
  const PyramidLevel& top() const { return levels.back(); }
};

// The structure of G_0: the relevant triangles and which of them share a triangle edge.
struct DualGraph {
  std::vector<int> triangle_ids;              // base vertex v stands for triangle triangle_ids[v]
  std::vector<std::array<int, 2>> adjacency;  // pairs of base vertices (u < v)
};
DualGraph dual_graph(const Triangulation& tri, const FilterResult& filter);

// The base level's content, independent of where it came from.
struct PyramidInput {
  std::vector<int> triangle_ids;              // base vertex v stands for triangle triangle_ids[v]
  Signals signals;                            // F × V: O_r of each base vertex
  std::vector<std::array<int, 2>> adjacency;  // pairs of base vertices (u < v), any order
  std::vector<double> dissimilarity;          // Δ(r1, r2) of each adjacency pair, in its order
};
// G_0 from its structure and stage 3's signals of its vertices and Δ of its adjacency.
PyramidInput pyramid_input(DualGraph graph, TriangleSignals signals);

// Decides the weight of edges above the base and which picked edges are contracted; a and b
// are vertex indices of `level`.
class MergeRule {
 public:
  virtual ~MergeRule() = default;
  // Weight of the edge between new vertices a and b that replaces parallel edges whose least
  // weight is `least_parallel`. Also gives the base weight, with least_parallel = Δ(r1, r2).
  virtual double weight(const PyramidLevel& level, int a, int b, double least_parallel) const = 0;
  // Whether the picked edge of weight w between a and b is contracted.
  virtual bool contract(const PyramidLevel& level, int a, int b, double w) const = 0;
};

std::unique_ptr<MergeRule> make_merge_rule(const PyramidOptions& options);

// Edge weights and carried signals are computed by `threads` threads; the pyramid does not
// depend on it. A MergeRule must be safe to call from several threads at once.
// The input's signals become G_0's (move it in to spare a copy). Without keep_level_signals only
// the top level keeps its signals (the parts' orientations; stage 5 reads no other), and each
// level's are carried up in place, over its own (the same sums): the signals are the
// largest data of dense tracks, and two levels of them are never held at once. Throws
// Error when the input is not a graph of its vertices or lacks a Δ for a pair.
Pyramid build_pyramid(PyramidInput input, const PyramidOptions& options, int threads = 1,
                      bool keep_level_signals = true);
Pyramid build_pyramid(PyramidInput input, const MergeRule& rule, int threads = 1, bool keep_level_signals = true);

}  // namespace armature
