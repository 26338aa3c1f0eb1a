// Items grouped by a key in one counting sort: the adjacency lists of a graph, the members of
// each contraction kernel, the sides at each point.
#pragma once

#include <vector>

namespace armature {

// Bucket b holds items[first[b] .. first[b + 1]), in the order they were put.
struct Buckets {
  std::vector<int> first, items;
};

// `put_all(put)` must call put(bucket, item) for every pair, the same pairs in the same order
// each time it is called (twice: to count, then to fill). Buckets are 0 .. num_buckets − 1.
template <typename PutAll>
Buckets counting_sort(int num_buckets, PutAll put_all) {
  Buckets b;
  b.first.assign(num_buckets + 1, 0);
  put_all([&b](int bucket, int) { ++b.first[bucket + 1]; });
  for (int k = 0; k < num_buckets; ++k) b.first[k + 1] += b.first[k];
  b.items.resize(b.first[num_buckets]);
  std::vector<int> fill(b.first.begin(), b.first.end() - 1);
  put_all([&b, &fill](int bucket, int item) { b.items[fill[bucket]++] = item; });
  return b;
}

}  // namespace armature
