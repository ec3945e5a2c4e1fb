#include "deterministic_random_device.hpp"

namespace ss::analogy::detail {
namespace {
thread_local SeededRandomDevice* t_active = nullptr;
}  // namespace

SeededRandomDevice::SeededRandomDevice(std::uint64_t seed) : rng_(seed), outer_(t_active) {
  t_active = this;
}

SeededRandomDevice::~SeededRandomDevice() { t_active = outer_; }

unsigned int SeededRandomDevice::next() { return static_cast<unsigned int>(rng_.next_u64() >> 32); }

}  // namespace ss::analogy::detail

// The linker's --wrap pair for std::random_device::_M_getval() (see the header). If a program links
// ss_analogy without the --wrap option, __real_... is undefined and the link fails, so the wrap
// cannot silently go missing.
extern "C" unsigned int __real__ZNSt13random_device9_M_getvalEv(void* self);

extern "C" unsigned int __wrap__ZNSt13random_device9_M_getvalEv(void* self) {
  if (ss::analogy::detail::t_active) return ss::analogy::detail::t_active->next();
  return __real__ZNSt13random_device9_M_getvalEv(self);
}
