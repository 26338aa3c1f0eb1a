// Whether found labels are a partition's: the peers' tests compare label vectors.
#pragma once

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

namespace armature::testing {

// Every true group's points share one found label ≥ 0, and no two groups share one.
inline ::testing::AssertionResult same_partition(const std::vector<int>& labels, const std::vector<int>& truth) {
  if (labels.size() != truth.size()) {
    return ::testing::AssertionFailure() << labels.size() << " labels for " << truth.size() << " points";
  }
  std::set<int> groups(truth.begin(), truth.end()), found;
  for (int g : groups) {
    std::set<int> of_group;
    for (size_t i = 0; i < truth.size(); ++i) {
      if (truth[i] == g) of_group.insert(labels[i]);
    }
    if (of_group.size() != 1) return ::testing::AssertionFailure() << "group " << g << " has " << of_group.size() << " labels";
    if (*of_group.begin() < 0) return ::testing::AssertionFailure() << "group " << g << " is unassigned";
    found.insert(*of_group.begin());
  }
  if (found.size() != groups.size()) return ::testing::AssertionFailure() << "groups share a label";
  return ::testing::AssertionSuccess();
}

}  // namespace armature::testing
