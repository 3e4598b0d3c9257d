// Counts heap allocations of the calling thread by interposing the C allocation functions (operator
// new in libstdc++ and Eigen's aligned_malloc both end in malloc). Linked into test binaries only.

#include <cstddef>
#include <cstdlib>

#include "test_support.hpp"

namespace {
thread_local bool counting = false;
thread_local long count = 0;
[[maybe_unused]] inline void note() {
  if (counting) ++count;
}
}  // namespace

#if IRK_COUNT_ALLOCATIONS
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
}

extern "C" {
void* malloc(std::size_t size) {
  note();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  note();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  note();
  return __libc_realloc(p, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  note();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  note();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  note();
  *out = __libc_memalign(alignment, size);
  return *out ? 0 : 12;  // ENOMEM
}
}

#endif  // IRK_COUNT_ALLOCATIONS

namespace irk::test {
bool allocationCountingAvailable() { return IRK_COUNT_ALLOCATIONS != 0; }
void beginCountingAllocations() {
  count = 0;
  counting = true;
}
long endCountingAllocations() {
  counting = false;
  return count;
}
}  // namespace irk::test
