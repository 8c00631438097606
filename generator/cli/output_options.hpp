#pragma once
// What every command does with its output options: an empty file name is a usage error (it used
// to be taken as "not given"), and the report printed to standard output must really arrive.
#include <CLI/CLI.hpp>
#include <initializer_list>
#include <iostream>
#include <string>

#include "io/atomic_file.hpp"

namespace pcdgen::cli {

inline CLI::Validator output_file() {
  return CLI::Validator(
      [](std::string& path) {
        return path.empty() ? std::string("an output file name must not be empty") : std::string();
      },
      "FILE", "output file");
}

// A directory option (generate -o, simulate --out): `-`, standard output for every file option,
// names no directory, so it is refused rather than made into a folder called `-`.
inline CLI::Validator output_directory() {
  return CLI::Validator(
      [](std::string& path) {
        if (path.empty()) return std::string("an output directory name must not be empty");
        if (path == "-")
          return std::string("'-' (standard output) cannot be a directory: write ./- for a directory named -");
        return std::string();
      },
      "DIR", "output directory");
}

// Whether one of the output options names standard output (`-` or /dev/stdout), which then
// carries that document alone.
inline bool writes_to_stdout(std::initializer_list<std::string> paths) {
  for (const std::string& p : paths)
    if (p == "-" || p == "/dev/stdout") return true;
  return false;
}

// Standard output that cannot be written (a full disk, /dev/full) is an output error (exit 1).
inline void print_to_stdout(const std::string& text) {
  std::cout << text;
  std::cout.flush();
  if (!std::cout) throw OutputError("standard output: error: writing failed");
}

}  // namespace pcdgen::cli
