// platform.hpp on the bare Cortex-M7 under QEMU: ARM semihosting calls (BKPT 0xAB with the
// operation in r0 and its argument block in r1, the Arm "Semihosting for AArch32 and AArch64"
// specification), which QEMU's -semihosting-config enable=on,target=native serves from the host.
// Written here rather than taken from newlib's rdimon because rdimon's stdio buffers come from
// malloc, and this build has no heap.
#include <cstdint>

#include "platform.hpp"

extern "C" {
extern std::uint32_t _stack_bottom[], _stack_top[];  // mps2_an500.ld
// The word the reset handler (startup_m7.c) paints the stack with: unlikely as data or address.
extern const std::uint32_t pcdgen_stack_pattern = 0xC0DE5A17u;
}

namespace pcdgen_embedded {
namespace {

enum Operation : int {
  sys_open = 0x01,
  sys_write0 = 0x04,
  sys_read = 0x06,
  sys_get_cmdline = 0x15,
  sys_exit = 0x18,
};
// SYS_EXIT's reasons: QEMU exits with status 0 for the first and 1 for any other.
constexpr std::uintptr_t application_exit = 0x20026, run_time_error = 0x20023;

int semihost(int operation, const void* argument) noexcept {
  register int r0 asm("r0") = operation;
  register const void* r1 asm("r1") = argument;
  asm volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

int trace_handle = -1;
char command_line[256];

std::size_t length(const char* s) noexcept {
  std::size_t n = 0;
  while (s[n]) ++n;
  return n;
}

// The deepest painted word that is no longer the pattern, scanning up from the stack's bottom.
const std::uint32_t* deepest_use() noexcept {
  const volatile std::uint32_t* p = _stack_bottom;
  while (p < _stack_top && *p == pcdgen_stack_pattern) ++p;
  return const_cast<const std::uint32_t*>(p);
}

}  // namespace

// The command line is QEMU's -semihosting-config arg=… values joined by spaces; the first is the
// program's name. No argument holds a space (the driver's paths are its own).
bool platform_arguments(int, char**, Arguments& out) noexcept {
  struct {
    char* buffer;
    int size;
  } block = {command_line, static_cast<int>(sizeof command_line - 1)};
  if (semihost(sys_get_cmdline, &block) != 0) return false;
  command_line[block.size] = '\0';
  char* p = command_line;
  bool first = true;
  while (*p) {
    while (*p == ' ') *p++ = '\0';
    if (!*p) break;
    if (!first) {
      if (out.count == max_arguments) return false;
      out.value[out.count++] = p;
    }
    first = false;
    while (*p && *p != ' ') ++p;
  }
  return true;
}

bool trace_open(const char* path) noexcept {
  struct {
    const char* name;
    int mode;  // 1: "rb"
    std::size_t size;
  } block = {path, 1, length(path)};
  trace_handle = semihost(sys_open, &block);
  return trace_handle != -1;
}

bool trace_read(void* buffer, std::size_t bytes) noexcept {
  auto* at = static_cast<unsigned char*>(buffer);
  while (bytes > 0) {
    struct {
      int handle;
      void* buffer;
      std::size_t size;
    } block = {trace_handle, at, bytes};
    const int left = semihost(sys_read, &block);  // the bytes not read
    if (left < 0 || static_cast<std::size_t>(left) >= bytes) return false;
    at += bytes - static_cast<std::size_t>(left);
    bytes = static_cast<std::size_t>(left);
  }
  return true;
}

void print(const char* text) noexcept { semihost(sys_write0, text); }

void stack_paint() noexcept {}  // the reset handler painted all of it

std::size_t stack_depth_below(const void* top) noexcept {
  const auto deepest = reinterpret_cast<std::uintptr_t>(deepest_use());
  const auto t = reinterpret_cast<std::uintptr_t>(top);
  return t > deepest ? t - deepest : 0;
}

std::size_t stack_high_water() noexcept { return stack_depth_below(_stack_top); }

void finish(bool ok) noexcept {
  // On AArch32 the reason is r1 itself, not a block.
  semihost(sys_exit, reinterpret_cast<const void*>(ok ? application_exit : run_time_error));
  for (;;) {
  }
}

// SysTick (Armv7-M ARM, B3.3): CSR enable | processor clock, no interrupt; the reload at its
// largest, so that it wraps every 2^24 ticks, more than any update takes.
namespace {
volatile std::uint32_t& systick(std::uintptr_t address) { return *reinterpret_cast<volatile std::uint32_t*>(address); }
constexpr std::uintptr_t syst_csr = 0xE000E010, syst_rvr = 0xE000E014, syst_cvr = 0xE000E018;
}  // namespace

bool tick_clock_start() noexcept {
  systick(syst_csr) = 0;
  systick(syst_rvr) = 0xFFFFFFu;
  systick(syst_cvr) = 0;  // any write clears it; it reloads on the next tick
  systick(syst_csr) = 0x5u;
  return true;
}

std::uint32_t tick_clock() noexcept { return systick(syst_cvr); }

extern "C" [[gnu::noipa]] void pcdgen_count_begin() noexcept { asm volatile("nop"); }
extern "C" [[gnu::noipa]] void pcdgen_count_end() noexcept { asm volatile("nop\n nop"); }

}  // namespace pcdgen_embedded

// The C start (startup_m7.c) ends and faults through these.
extern "C" [[noreturn]] void pcdgen_exit(int ok) { pcdgen_embedded::finish(ok != 0); }
extern "C" void pcdgen_fault() {
  pcdgen_embedded::print("error: processor fault (HardFault, BusFault, UsageFault, ...)\n");
  pcdgen_embedded::finish(false);
}
