#include "io/content_hash.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <stdexcept>

#include "io/text.hpp"

namespace pcdgen {

std::string content_hash(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return fmt::format("{:016x}", h);
}

std::string file_hash(const std::string& path) {
  const std::optional<std::string> text = read_file(path);
  if (!text) throw std::runtime_error(path + ": error: cannot open");
  return content_hash(*text);
}

}  // namespace pcdgen
