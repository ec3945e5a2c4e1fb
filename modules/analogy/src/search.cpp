#include "search.hpp"

#include <limits>
#include <mutex>

#include <flann/flann.hpp>

#include "deterministic_random_device.hpp"

namespace ss::analogy::detail {

float distance2(const float* a, const float* b, int dims, float bound) {
  float d = 0.f;
  int i = 0;
  // Blocks of 8 so the compiler vectorises; check the bound once per block.
  for (; i + 8 <= dims; i += 8) {
    float s = 0.f;
    for (int k = 0; k < 8; ++k) {
      const float t = a[i + k] - b[i + k];
      s += t * t;
    }
    d += s;
    if (d > bound) return d;
  }
  for (; i < dims; ++i) {
    const float t = a[i] - b[i];
    d += t * t;
  }
  return d;
}

namespace {

class ExactSearch final : public NearestSearch {
 public:
  explicit ExactSearch(const FeatureTable& t) : t_(t) {}
  int nearest(const float* q, float& dist2) const override {
    int best = -1;
    float bd = std::numeric_limits<float>::infinity();
    for (int i = 0; i < t_.rows; ++i) {
      const float d = distance2(t_.row(i), q, t_.dims, bd);
      if (d < bd) {
        bd = d;
        best = i;
      }
    }
    dist2 = bd;
    return best;
  }

 private:
  FeatureTable t_;
};

class FlannSearch final : public NearestSearch {
 public:
  FlannSearch(const FeatureTable& t, int trees, int checks, std::uint32_t seed)
      : t_(t),
        index_(flann::Matrix<float>(const_cast<float*>(t.data), static_cast<size_t>(t.rows),
                                    static_cast<size_t>(t.dims)),
               flann::KDTreeIndexParams(trees)),
        search_(checks) {
    search_.cores = 1;
    build(seed);
  }

  int nearest(const float* q, float& dist2) const override {
    std::size_t idx = 0;
    float d = 0.f;
    flann::Matrix<float> query(const_cast<float*>(q), 1, static_cast<size_t>(t_.dims));
    flann::Matrix<std::size_t> indices(&idx, 1, 1);
    flann::Matrix<float> dists(&d, 1, 1);
    index_.knnSearch(query, indices, dists, 1, search_);
    dist2 = d;
    return static_cast<int>(idx);
  }

 private:
  // The stock FLANN KDTreeIndex draws from two sources while it builds its trees: std::rand()
  // (flann::rand_int, the split dimension among the most variable ones), which we seed with
  // flann::seed_random, and std::random_device (the point shuffle before each tree), which the
  // --wrap'ed random_device answers from `seed` while the SeededRandomDevice scope is active (see
  // deterministic_random_device.hpp). std::rand() is process-wide state: the mutex keeps two of
  // our builds from interleaving, but anything else in the process calling std::rand() on another
  // thread during a build would change the trees, and the build leaves std::rand() reseeded.
  void build(std::uint32_t seed) {
    static std::mutex m;
    const std::lock_guard<std::mutex> lock(m);
    const SeededRandomDevice device(seed);
    flann::seed_random(seed);
    index_.buildIndex();
  }

  FeatureTable t_;
  mutable flann::KDTreeIndex<flann::L2<float>> index_;
  flann::SearchParams search_;
};

}  // namespace

std::unique_ptr<NearestSearch> make_exact_search(const FeatureTable& table) {
  return std::make_unique<ExactSearch>(table);
}

std::unique_ptr<NearestSearch> make_flann_search(const FeatureTable& table, int trees, int checks,
                                                 std::uint32_t seed) {
  return std::make_unique<FlannSearch>(table, trees, checks, seed);
}

}  // namespace ss::analogy::detail
