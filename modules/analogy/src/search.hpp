// Nearest neighbour of a feature vector among all of A's: FLANN's randomized kd-trees or exact.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

namespace ss::analogy::detail {

// A's features: rows x dims floats, row-major; the search keeps a pointer, not a copy.
struct FeatureTable {
  const float* data = nullptr;
  int rows = 0;
  int dims = 0;
  const float* row(int i) const { return data + static_cast<std::ptrdiff_t>(i) * dims; }
};

class NearestSearch {
 public:
  virtual ~NearestSearch() = default;
  // Index of the nearest row to q and its squared Euclidean distance.
  virtual int nearest(const float* q, float& dist2) const = 0;
};

// Squared Euclidean distance, stopping early once it exceeds `bound` (the result is then > bound).
float distance2(const float* a, const float* b, int dims, float bound);

// Brute force over every row; ties go to the lowest index. Stops summing a row once it exceeds the
// best so far, which changes nothing but the time.
std::unique_ptr<NearestSearch> make_exact_search(const FeatureTable& table);

// FLANN randomized kd-trees (trees, checks), built from a generator seeded with `seed`.
std::unique_ptr<NearestSearch> make_flann_search(const FeatureTable& table, int trees, int checks,
                                                 std::uint32_t seed);

}  // namespace ss::analogy::detail
