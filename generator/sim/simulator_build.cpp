#include "sim/simulator_build.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/content_hash.hpp"
#include "io/install_paths.hpp"

namespace pcdgen {
namespace fs = std::filesystem;

namespace {

std::string compiler() {
  const char* cxx = std::getenv("CXX");
  return cxx && *cxx ? cxx : "c++";
}

// Shell quoting for paths we pass to the compiler (our own paths; still quoted, never trusted).
std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string runtime_fingerprint() {
  std::string all;
  const fs::path dir = fs::path(runtime_directory()) / "pcdgen";
  std::vector<fs::path> headers;
  for (const auto& e : fs::directory_iterator(dir)) headers.push_back(e.path());
  std::sort(headers.begin(), headers.end());
  for (const auto& h : headers) {
    std::ifstream in(h, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    all += h.filename().string() + "\n" + text.str();
  }
  return content_hash(all);
}

}  // namespace

std::string cache_directory() {
  if (const char* d = std::getenv("PCDGEN_CACHE_DIR")) return d;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::string(x) + "/pcdgen";
  if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.cache/pcdgen";
  return "/tmp/pcdgen-cache";
}

SimulatorBuild build_simulator(const std::string& system, const EmittedFiles& files, const std::string& main_source) {
  const std::string flags = "-std=c++20 -O2 -DNDEBUG -Wall -Wextra -Wpedantic";
  std::string key_material = compiler() + "\n" + flags + "\n" + runtime_fingerprint() + "\n" + main_source;
  for (const auto& [path, content] : files) key_material += path + "\n" + content;
  const fs::path dir = fs::path(cache_directory()) / (system + "-" + content_hash(key_material));
  const fs::path binary = dir / "simulate";
  if (fs::exists(binary)) return {binary.string(), true};

  fs::create_directories(dir);
  write_emitted_files(files, (dir / "include").string());
  write_file_atomically((dir / "main.cpp").string(), main_source);
  const fs::path temporary = dir / ("simulate.tmp." + std::to_string(::getpid()));
  const fs::path log = dir / "compile.log";
  const std::string command = compiler() + " " + flags + " -I" + quote(runtime_directory()) + " -I" +
                              quote((dir / "include").string()) + " -isystem " + quote(eigen_include_directory()) +
                              " " + quote((dir / "main.cpp").string()) + " -o " + quote(temporary.string()) + " > " +
                              quote(log.string()) + " 2>&1";
  if (std::system(command.c_str()) != 0) {
    std::ifstream in(log);
    std::ostringstream text;
    text << in.rdbuf();
    fs::remove(temporary);
    throw std::runtime_error("compiling the simulator failed (" + command + "):\n" + text.str());
  }
  fs::rename(temporary, binary);
  return {binary.string(), false};
}

}  // namespace pcdgen
