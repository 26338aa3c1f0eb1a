// The median the estimators here take: the element of rank ⌊n/2⌋ (the upper one of an even
// count), found by selection, not sorting.
#pragma once

#include <algorithm>
#include <vector>

namespace armature {

// 0 for no values.
inline double upper_median(std::vector<double> values) {
  if (values.empty()) return 0;
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

}  // namespace armature
