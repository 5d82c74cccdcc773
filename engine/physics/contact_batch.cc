#include "engine/physics/contact_batch.h"

#include <atomic>
#include <cstdlib>
#include <cstring>

namespace graindem {

#if defined(__x86_64__)
// Defined in contact_batch_avx2.cc (compiled for AVX2); only read after the CPU check.
extern const ContactBatchLaw kContactBatchLawsAvx2[8];
#endif

namespace {

bool CpuHasAvx2() {
#if defined(__x86_64__)
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

bool ScalarRequested() {
  const char* isa = std::getenv("GRAINDEM_CONTACT_ISA");
  return isa != nullptr && std::strcmp(isa, "scalar") == 0;
}

std::atomic<bool>& ForcedScalar() {
  static std::atomic<bool> forced{ScalarRequested()};
  return forced;
}

bool UseAvx2() {
  static const bool has_avx2 = CpuHasAvx2();
  return has_avx2 && !ForcedScalar().load(std::memory_order_relaxed);
}

}  // namespace

ContactBatchLaw SelectContactBatchLaw(bool friction, bool rolling, bool limit_force) {
#if defined(__x86_64__)
  if (!UseAvx2()) return nullptr;
  return kContactBatchLawsAvx2[(friction ? 1 : 0) | (rolling ? 2 : 0) | (limit_force ? 4 : 0)];
#else
  (void)friction, (void)rolling, (void)limit_force;
  return nullptr;
#endif
}

const char* ContactInstructionSet() { return UseAvx2() ? "avx2" : "scalar"; }

void ForceScalarContacts(bool scalar) { ForcedScalar().store(scalar, std::memory_order_relaxed); }

}  // namespace graindem
