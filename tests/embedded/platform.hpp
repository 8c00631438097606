#pragma once
// What the replay harness (replay.cpp) needs from the machine it runs on, and nothing more: its
// arguments, the trace file's bytes, a line of text out, the stack's high-water mark and the exit.
// platform_semihosting.cpp implements it on the bare Cortex-M7 (ARM semihosting under QEMU, no C
// library I/O, no heap), platform_linux.cpp on aarch64 Linux (POSIX read/write).
#include <cstddef>
#include <cstdint>

namespace pcdgen_embedded {

inline constexpr int max_arguments = 4;

struct Arguments {
  int count = 0;
  const char* value[max_arguments] = {};
};

// The harness's arguments after the program name: the trace path, then an optional sample limit.
bool platform_arguments(int argc, char** argv, Arguments& out) noexcept;
bool trace_open(const char* path) noexcept;
bool trace_read(void* buffer, std::size_t bytes) noexcept;  // exactly `bytes`, or false
void print(const char* text) noexcept;
// Paints the stack below the caller with the pattern stack_depth_below() looks for (aarch64
// Linux; on the Cortex-M7 the reset handler has painted the whole stack already).
void stack_paint() noexcept;
// The deepest the stack has been below `top` (a stack address of the caller's frame), in bytes,
// from the pattern painted before the run; 0 if the painted area was never reached.
std::size_t stack_depth_below(const void* top) noexcept;
// The deepest the whole program's stack has been, from the top of its stack, in bytes.
std::size_t stack_high_water() noexcept;
[[noreturn]] void finish(bool ok) noexcept;

// A down-counting 24-bit clock for instruction counts over a whole run: on the Cortex-M7 the
// SysTick timer at the core clock, which under QEMU's -icount advances by a fixed amount per
// executed instruction (run_embedded.py converts and checks it against the exact count). False
// and 0 where there is none (aarch64 Linux under qemu-user, which has no -icount).
bool tick_clock_start() noexcept;
std::uint32_t tick_clock() noexcept;

// Called around the counted updates; never inlined, so QEMU's execution log names them and the
// driver counts the instructions between (run_embedded.py, docs/embedded.md).
extern "C" void pcdgen_count_begin() noexcept;
extern "C" void pcdgen_count_end() noexcept;

}  // namespace pcdgen_embedded
