// An order of items by where they are in the image, so that consecutive items touch nearby
// trajectories and those stay in cache: the Morton (Z-order) code of their position, quantised
// to 16 bits per axis over the items' bounding box. Only the order of work changes with it,
// never a result.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

namespace armature {

inline std::vector<int> spatial_order(const std::vector<Eigen::Vector2d>& positions) {
  const int n = static_cast<int>(positions.size());
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  if (n == 0) return order;
  Eigen::Vector2d lo = positions[0], hi = positions[0];
  for (const auto& p : positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Eigen::Vector2d scale = 65535.0 / (hi - lo).cwiseMax(1e-12).array();
  auto spread = [](uint64_t v) {  // bit i of v to bit 2i
    v = (v | (v << 8)) & 0x00FF00FFu;
    v = (v | (v << 4)) & 0x0F0F0F0Fu;
    v = (v | (v << 2)) & 0x33333333u;
    return (v | (v << 1)) & 0x55555555u;
  };
  // A coordinate that is not finite (which callers refuse elsewhere) goes to cell 0.
  auto cell = [](double c) {
    return std::isfinite(c) ? static_cast<uint64_t>(std::clamp(c, 0.0, 65535.0)) : uint64_t{0};
  };
  std::vector<uint64_t> code(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d q = (positions[i] - lo).cwiseProduct(scale);
    code[i] = spread(cell(q.x())) | (spread(cell(q.y())) << 1);
  }
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return code[a] < code[b] || (code[a] == code[b] && a < b); });
  return order;
}

}  // namespace armature
