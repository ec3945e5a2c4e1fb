// A seeded stand-in for std::random_device, for third-party code that seeds itself from it.
//
// FLANN 1.9.2's KDTreeIndex::buildIndexImpl() shuffles the points with
// `std::random_device rd; std::mt19937 g(rd());`, so two builds of the same index differ. In
// libstdc++ (GCC 12) random_device::operator()() is inline and calls the out-of-line
// std::random_device::_M_getval(); every program linking ss_analogy is linked with
// -Wl,--wrap=_ZNSt13random_device9_M_getvalEv (modules/analogy/CMakeLists.txt), which sends the
// calls in our objects (FLANN's header code is instantiated in search.cpp) to
// deterministic_random_device.cpp. While a SeededRandomDevice scope is active on the calling thread
// those calls return numbers from an ss::Rng seeded with the scope's seed; otherwise they go on to
// the real random_device. Scopes nest (the innermost wins) and are per thread.
#pragma once

#include <cstdint>

#include "ss/core/rng.hpp"

namespace ss::analogy::detail {

class SeededRandomDevice {
 public:
  explicit SeededRandomDevice(std::uint64_t seed);
  ~SeededRandomDevice();
  SeededRandomDevice(const SeededRandomDevice&) = delete;
  SeededRandomDevice& operator=(const SeededRandomDevice&) = delete;

  // The next value std::random_device::operator()() returns inside this scope.
  unsigned int next();

 private:
  Rng rng_;
  SeededRandomDevice* outer_;
};

}  // namespace ss::analogy::detail
