// platform.hpp on aarch64 Linux (a Raspberry-Pi-class computer; here qemu-aarch64): POSIX
// open/read/write on the trace and stdout. The stack is painted below main's frame at start, as
// the Cortex-M7's reset handler paints its whole stack, so both report a high-water mark the same
// way.
#include <fcntl.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "platform.hpp"

namespace pcdgen_embedded {
namespace {

constexpr std::uint32_t pattern = 0xC0DE5A17u;
constexpr std::size_t painted_words = 64 * 1024;  // 256 KiB below main: far more than an update needs
std::uintptr_t painted_bottom = 0, painted_top = 0;
int trace_fd = -1;

}  // namespace

bool platform_arguments(int argc, char** argv, Arguments& out) noexcept {
  if (argc - 1 > max_arguments) return false;
  for (int i = 1; i < argc; ++i) out.value[out.count++] = argv[i];
  return true;
}

bool trace_open(const char* path) noexcept {
  trace_fd = ::open(path, O_RDONLY | O_CLOEXEC);
  return trace_fd >= 0;
}

bool trace_read(void* buffer, std::size_t bytes) noexcept {
  auto* at = static_cast<char*>(buffer);
  while (bytes > 0) {
    const ssize_t got = ::read(trace_fd, at, bytes);
    if (got <= 0) return false;
    at += got;
    bytes -= static_cast<std::size_t>(got);
  }
  return true;
}

void print(const char* text) noexcept {
  std::size_t left = std::strlen(text);
  while (left > 0) {
    const ssize_t put = ::write(STDOUT_FILENO, text, left);
    if (put <= 0) return;
    text += put;
    left -= static_cast<std::size_t>(put);
  }
}

// The array is this frame's, so it lies just below the caller's frame, where the calls main makes
// next will put theirs. noipa: it must stay a call with its own frame.
[[gnu::noipa]] void stack_paint() noexcept {
  volatile std::uint32_t area[painted_words];
  for (std::size_t i = 0; i < painted_words; ++i) area[i] = pattern;
  painted_bottom = reinterpret_cast<std::uintptr_t>(&area[0]);
  painted_top = reinterpret_cast<std::uintptr_t>(&area[painted_words]);
}

std::size_t stack_depth_below(const void* top) noexcept {
  const auto* p = reinterpret_cast<const volatile std::uint32_t*>(painted_bottom);
  const auto* end = reinterpret_cast<const volatile std::uint32_t*>(painted_top);
  while (p < end && *p == pattern) ++p;
  const auto deepest = reinterpret_cast<std::uintptr_t>(p);
  const auto t = reinterpret_cast<std::uintptr_t>(top);
  return t > deepest ? t - deepest : 0;
}

// From the top of the painted area, just below main's frame: Linux's own start-up frames above
// main are not the program's to size.
std::size_t stack_high_water() noexcept { return stack_depth_below(reinterpret_cast<const void*>(painted_top)); }

void finish(bool ok) noexcept { std::_Exit(ok ? 0 : 1); }

bool tick_clock_start() noexcept { return false; }
std::uint32_t tick_clock() noexcept { return 0; }

extern "C" [[gnu::noipa]] void pcdgen_count_begin() noexcept { asm volatile("nop"); }
extern "C" [[gnu::noipa]] void pcdgen_count_end() noexcept { asm volatile("nop\n nop"); }

}  // namespace pcdgen_embedded
