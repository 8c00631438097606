#include "io/temporary_directory.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <vector>

#include "io/atomic_file.hpp"

namespace pcdgen {

TemporaryDirectory::TemporaryDirectory(const std::string& purpose) {
  std::error_code ec;
  std::filesystem::path base = std::filesystem::temp_directory_path(ec);  // $TMPDIR, else /tmp
  if (ec) base = "/tmp";
  std::string pattern = (std::filesystem::absolute(base, ec) / ("pcdgen-" + purpose + "-XXXXXX")).string();
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  if (!::mkdtemp(name.data()))
    throw OutputError(base.string() + ": error: cannot make a temporary directory: " + std::strerror(errno));
  path_ = name.data();
}

TemporaryDirectory::~TemporaryDirectory() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);  // never throws; a failure leaves it to the system's cleaning
}

}  // namespace pcdgen
