#pragma once
// The trace file that carries a host closed-loop run to the cross-compiled controllers
// (docs/embedded.md): a header, then one record per control sample of doubles
//   t, q[n], qdot[n], u_host[ni], status_host
// in the host's byte order (every target here is little-endian IEEE 754, checked by the magic and
// a known double). Plain structs of fixed-width fields, so the same header compiles for the host,
// newlib on the Cortex-M7 and glibc on aarch64 without any serialisation library.
#include <cstdint>

namespace pcdgen_embedded {

inline constexpr std::uint32_t trace_magic = 0x50434454u;  // "PCDT"
inline constexpr std::uint32_t trace_version = 1;
inline constexpr double trace_probe = 1.0 / 3.0;  // a double whose bits the reader checks

// Which ControlLoop::Config::controller the run used, as stored (pcdgen::Controller's order is
// the runtime's business; the trace keeps its own stable numbers).
enum class TraceController : std::uint32_t { pbvc = 0, pbsc = 1 };

struct TraceHeader {
  std::uint32_t magic = trace_magic;
  std::uint32_t version = trace_version;
  std::uint32_t n = 0, ni = 0;  // Model::n and Model::ni of the system the trace is for
  std::uint32_t samples = 0;
  std::uint32_t controller = 0;  // TraceController
  double period = 0;             // the control period the host's loop was configured with
  double probe = trace_probe;
};

// Doubles per record: t, q, qdot, u, status.
constexpr std::uint32_t record_doubles(std::uint32_t n, std::uint32_t ni) { return 1 + 2 * n + ni + 1; }

}  // namespace pcdgen_embedded
