// Target side of `make embedded` (docs/embedded.md): replays a host trace (trace_format.hpp)
// through pcdgen::ControlLoop, cross-compiled, and compares every command u with the host's.
// Prints one line the driver (run_embedded.py) parses:
//   result samples=N rel=0x… pointwise=0x… abs=0x… peak=0x… worst=K status_mismatch=M stack=B update_stack=B
//          ticks=T ticks_max=X
// with the doubles as their IEEE bits in hex: the target formats no floating point, so the
// Cortex-M7 build needs no printf (which would need a heap) and nothing is rounded on the way.
//
// abs is the largest |u_i − u_host,i| over the run, peak the largest |u_host,i|, and rel = abs /
// peak: the difference against the command's full scale, the number `make embedded` bounds.
// pointwise is the largest max_i |u_i − u_host,i| / max_i |u_host,i| of a single sample: after
// the stop rule u is ~1e-13 N m, a difference of O(1) terms, so a last-bit difference in them is a
// large fraction of it; docs/embedded.md shows both.
// ticks and ticks_max are the tick clock's (platform.hpp) sum and largest value over the updates,
// 0 where there is none.
//
// Arguments: TRACE [LIMIT]; with LIMIT, only the first LIMIT samples, with pcdgen_count_begin()
// and pcdgen_count_end() around each update (the instruction-counting run).
#include <pcdgen/controller.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>

#include PCDGEN_EMBEDDED_HEADER
#include "platform.hpp"
#include "trace_format.hpp"

namespace {

using Model = PCDGEN_EMBEDDED_NS::Model;
namespace pe = pcdgen_embedded;

// The controller and the record live in static storage: the formation's ControlLoop holds every
// scratch matrix by value, too much for a microcontroller's stack (and it is how firmware keeps it).
pcdgen::ControlLoop<Model> loop;
double record[pe::record_doubles(Model::n, Model::ni)];

// A line of text built without printf.
struct Line {
  char text[384] = {};
  std::size_t size = 0;
  Line& operator<<(const char* s) {
    while (*s && size + 1 < sizeof text) text[size++] = *s++;
    text[size] = '\0';
    return *this;
  }
  Line& operator<<(std::uint64_t v) {
    char digits[24];
    int k = 0;
    do digits[k++] = static_cast<char>('0' + v % 10), v /= 10;
    while (v);
    char s[24];
    for (int i = 0; i < k; ++i) s[i] = digits[k - 1 - i];
    s[k] = '\0';
    return *this << static_cast<const char*>(s);
  }
  Line& hex(double d) {
    std::uint64_t bits;
    std::memcpy(&bits, &d, sizeof bits);
    char s[19] = "0x";
    for (int i = 0; i < 16; ++i) s[2 + i] = "0123456789abcdef"[(bits >> (60 - 4 * i)) & 0xf];
    s[18] = '\0';
    return *this << static_cast<const char*>(s);
  }
};

[[noreturn]] void fail(const char* what) {
  Line line;
  line << "error: " << what << "\n";
  pe::print(line.text);
  pe::finish(false);
}

// Parses a decimal sample limit; 0 when absent.
std::uint32_t parse_limit(const char* s) {
  std::uint32_t v = 0;
  if (!*s) fail("empty sample limit");
  for (; *s; ++s) {
    if (*s < '0' || *s > '9' || v > 100000000u) fail("bad sample limit");
    v = v * 10 + static_cast<std::uint32_t>(*s - '0');
  }
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  pe::stack_paint();
  pe::Arguments args;
  if (!pe::platform_arguments(argc, argv, args) || args.count < 1) fail("usage: replay TRACE [LIMIT]");
  const std::uint32_t limit = args.count > 1 ? parse_limit(args.value[1]) : 0;
  if (!pe::trace_open(args.value[0])) fail("cannot open the trace");
  pe::TraceHeader h;
  if (!pe::trace_read(&h, sizeof h)) fail("trace too short for its header");
  if (h.magic != pe::trace_magic || h.version != pe::trace_version || h.probe != pe::trace_probe)
    fail("not a trace of this version and byte order");
  if (h.n != Model::n || h.ni != Model::ni) fail("the trace is of another system");
  if (h.controller > static_cast<std::uint32_t>(pe::TraceController::pbsc)) fail("unknown controller");

  pcdgen::ControlLoop<Model>::Config config;
  config.controller = h.controller == static_cast<std::uint32_t>(pe::TraceController::pbvc) ? pcdgen::Controller::pbvc
                                                                                            : pcdgen::Controller::pbsc;
  config.period = h.period;
  loop.configure(config);

  const std::uint32_t samples = limit > 0 && limit < h.samples ? limit : h.samples;
  double max_pointwise = 0, max_abs = 0, peak = 0;
  std::uint64_t worst = 0, status_mismatch = 0, ticks = 0, ticks_max = 0;
  const bool clock = pe::tick_clock_start();
  // main's frame: the stack used below it is that of the deepest call main makes, update() (the
  // trace reads and the comparison are a few words deep).
  volatile char frame = 0;
  pcdgen::Vec<Model::n> q, qdot;
  pcdgen::Vec<Model::ni> u, u_host;
  for (std::uint32_t k = 0; k < samples; ++k) {
    if (!pe::trace_read(record, sizeof record)) fail("trace shorter than its header says");
    std::size_t j = 0;
    const double t = record[j++];
    for (int i = 0; i < Model::n; ++i) q(i) = record[j++];
    for (int i = 0; i < Model::n; ++i) qdot(i) = record[j++];
    for (int i = 0; i < Model::ni; ++i) u_host(i) = record[j++];
    const double status_host = record[j++];
    if (k == 0 && loop.activate(t, q, qdot) != pcdgen::control_ok) fail("activate refused the first state");
    // The exact count (between the markers) leaves out the clock's reads; the ticks include the
    // markers' calls, a handful of instructions.
    const std::uint32_t before = clock ? pe::tick_clock() : 0;
    if (limit > 0) pe::pcdgen_count_begin();
    const unsigned status = loop.update(t, q, qdot, u);
    if (limit > 0) pe::pcdgen_count_end();
    const std::uint32_t after = clock ? pe::tick_clock() : 0;
    const std::uint64_t elapsed = (before - after) & 0xFFFFFFu;  // it counts down, modulo 2^24
    ticks += elapsed;
    if (elapsed > ticks_max) ticks_max = elapsed;
    status_mismatch += static_cast<double>(status) != status_host;
    double diff = 0, scale = 0;
    for (int i = 0; i < Model::ni; ++i) {
      const double d = std::fabs(u(i) - u_host(i));
      if (!(d <= diff)) diff = d;  // keeps a NaN, which std::fmax would drop
      scale = std::fmax(scale, std::fabs(u_host(i)));
    }
    // NaN never compares greater: a non-finite difference is made infinite so that it is seen.
    if (!(diff == diff)) diff = INFINITY;
    const double pointwise = scale > 0 ? diff / scale : diff;  // both zero: 0
    max_pointwise = std::fmax(max_pointwise, pointwise);
    if (diff > max_abs) max_abs = diff, worst = k;
    peak = std::fmax(peak, scale);
  }
  // Every update has run: the painted stack holds the deepest of them.
  const std::size_t update_stack = pe::stack_depth_below(const_cast<const char*>(&frame));
  Line line;
  const double rel = peak > 0 ? max_abs / peak : max_abs;
  line << "result samples=" << static_cast<std::uint64_t>(samples) << " rel=";
  line.hex(rel) << " pointwise=";
  line.hex(max_pointwise) << " abs=";
  line.hex(max_abs) << " peak=";
  line.hex(peak) << " worst=" << worst << " status_mismatch=" << status_mismatch
                 << " stack=" << static_cast<std::uint64_t>(pe::stack_high_water())
                 << " update_stack=" << static_cast<std::uint64_t>(update_stack) << " ticks=" << ticks
                 << " ticks_max=" << ticks_max << "\n";
  pe::print(line.text);
  pe::finish(true);
}
