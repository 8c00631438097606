// The negative check of the Cortex-M7 build's "no heap" (run_embedded.py): linked like the replay
// program, this must link as it is and fail to link with one of
//   -DPCDGEN_PROBE_MALLOC  (malloc → the undefined __wrap_malloc),
//   -DPCDGEN_PROBE_NEW     (operator new → undefined: no libstdc++ or libsupc++ on the link line),
//   -DPCDGEN_PROBE_PRINTF  (newlib's stdio allocates its buffers and float digits → no _sbrk).
// So a controller that allocated, directly or through the C library, could not be built.
#include <cstdio>
#include <cstdlib>

#include "platform.hpp"

// Where the allocations go: a volatile pointer, so that the compiler can elide none of them.
void* volatile escape = nullptr;

int main() {
  volatile int sink = 0;
#if defined(PCDGEN_PROBE_MALLOC)
  escape = std::malloc(16);
  sink = escape != nullptr;
#elif defined(PCDGEN_PROBE_NEW)
  escape = new int(1);
  sink = escape != nullptr;
#elif defined(PCDGEN_PROBE_PRINTF)
  std::printf("%f\n", 1.5);
#endif
  pcdgen_embedded::print(sink ? "allocated\n" : "no allocation\n");
  return 0;
}
