// SPDX-License-Identifier: MIT
// pcdgen runtime (runtime/LICENSE): MIT, so that it can ship in a robot's firmware.
#pragma once
// Where a spec's plant.mjcf is: relative to the spec's folder and inside it, a regular file of at
// most mjcf_size_limit bytes. One rule for `pcdgen simulate --plant mujoco` (spec/plant_block.cpp,
// when the plant is used) and the Python module's simulate(plant="mujoco"), which resolves it
// against the spec compile() was given (python_mujoco.hpp).
#include <sys/stat.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace pcdgen {

// The largest MJCF file accepted, in bytes.
inline constexpr long mjcf_size_limit = 4L << 20;

// The MJCF's path, absolute and without symbolic links; empty with `problem` set when it is not
// acceptable (the message as spec/plant_block.cpp words it, for the location of plant.mjcf).
inline std::string resolve_mjcf_path(const std::string& spec_file, const std::string& mjcf, std::string& problem) {
  namespace fs = std::filesystem;
  problem.clear();
  const auto fail = [&](std::string message) {
    problem = std::move(message);
    return std::string();
  };
  if (spec_file.empty() || spec_file == "-" || spec_file.front() == '<')
    return fail("a spec with 'plant.mjcf' must be read from a file (the MJCF is found relative to its folder)");
  std::error_code ec;
  const fs::path folder = fs::canonical(fs::absolute(fs::path(spec_file), ec).parent_path(), ec);
  if (ec) return fail("cannot resolve the spec's folder: " + ec.message());
  const fs::path resolved = fs::canonical(folder / fs::path(mjcf), ec);
  if (ec) return fail("'plant.mjcf': cannot open '" + mjcf + "' in the spec's folder: " + ec.message());
  // A symbolic link inside the folder may point out of it: judged after resolving.
  const std::string inside = resolved.string(), root = folder.string();
  if (inside.compare(0, root.size(), root) != 0 ||
      (inside.size() > root.size() && root != "/" && inside[root.size()] != '/'))
    return fail("'plant.mjcf' resolves to " + inside + ", outside the spec's folder");
  struct stat st {};
  if (::stat(inside.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return fail("'plant.mjcf' is not a regular file");
  if (st.st_size > mjcf_size_limit)
    return fail("'plant.mjcf' is larger than " + std::to_string(mjcf_size_limit >> 20) + " MiB");
  return inside;
}

}  // namespace pcdgen
