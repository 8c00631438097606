#include "sim/simulator_build.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "io/content_hash.hpp"
#include "io/install_paths.hpp"
#include "io/subprocess.hpp"
#include "io/text.hpp"
#include "sim/progress.hpp"
#include "sim/simulator_cache.hpp"

namespace pcdgen {
namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kFlags = {"-std=c++20", "-O2", "-DNDEBUG", "-Wall", "-Wextra", "-Wpedantic"};

std::string command_line(const std::vector<std::string>& words) { return joined(words, " "); }

std::string runtime_fingerprint() {
  std::string all;
  const fs::path dir = fs::path(runtime_directory()) / "pcdgen";
  std::vector<fs::path> headers;
  for (const auto& e : fs::directory_iterator(dir)) headers.push_back(e.path());
  std::sort(headers.begin(), headers.end());
  for (const auto& h : headers) {
    all += h.filename().string() + "\n" + read_file(h.string()).value_or("");
  }
  return content_hash(all);
}

// What identifies the compiler beyond its name: `--version` changes with an upgrade.
std::string compiler_identity(const std::vector<std::string>& cxx) {
  std::vector<std::string> argv = cxx;
  argv.push_back("--version");
  SubprocessOptions options;
  options.limits = {60, 0};
  const SubprocessResult r = run_process(argv, "", options);
  if (!r.started)
    throw std::runtime_error("cannot run the compiler '" + command_line(cxx) +
                             "' (set CXX to choose another): " + r.error);
  return r.output;
}

// Writes the sources into the (locked) entry and compiles them there; the compiler's standard
// output and error go to <entry>/compile.log through a descriptor.
void compile(const std::string& entry, const std::vector<std::string>& cxx, const EmittedFiles& files,
             const std::string& main_source, const std::vector<std::string>& libraries, bool quiet) {
  write_emitted_files(files, entry + "/include");
  write_file_atomically(entry + "/main.cpp", main_source);
  const std::string built = entry + "/simulate.tmp." + std::to_string(::getpid());
  const std::string log = entry + "/compile.log";
  UniqueFd log_fd(::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0600));
  if (!log_fd) throw OutputError(log + ": error: cannot write the compiler log: " + std::strerror(errno));
  // Absolute paths: no argument can begin with '-' and be taken for an option.
  std::vector<std::string> argv = cxx;
  argv.insert(argv.end(), kFlags.begin(), kFlags.end());
  argv.insert(argv.end(), {"-I" + fs::absolute(runtime_directory()).string(), "-I" + entry + "/include", "-isystem",
                           fs::absolute(eigen_include_directory()).string(), entry + "/main.cpp", "-o", built});
  argv.insert(argv.end(), libraries.begin(), libraries.end());
  SubprocessOptions options;
  options.limits = {0, 0};  // a large system may compile for minutes; Ctrl-C still stops it
  options.out = {ChildStream::file, log_fd.get()};
  options.err = {ChildStream::file, log_fd.get()};
  SubprocessResult r;
  try {
    const Progress progress("compiling the simulator (10–40 s; cached for the next run)", quiet);
    r = run_process(argv, "", options);
  } catch (...) {
    fs::remove(built);
    throw;
  }
  log_fd.reset();
  if (!r.started || r.exit_code != 0) {
    std::error_code ec;
    fs::remove(built, ec);
    const std::string how = !r.started ? r.error : r.exit_code >= 0 ? "exit " + std::to_string(r.exit_code) : r.error;
    const std::string text = read_file(log).value_or("");
    // A full disk is the machine's state, not a fault of pcdgen's: an output error (exit 1).
    if (text.find("No space left on device") != std::string::npos) {
      std::error_code tmp_ec;
      throw OutputError(entry +
                        ": error: no space left on device while compiling the simulator (the compiler writes "
                        "here and to its temporary directory, " +
                        fs::temp_directory_path(tmp_ec).string() + ")");
    }
    throw std::runtime_error("compiling the simulator failed (" + how + "): " + command_line(argv) + "\n" + text);
  }
  install_binary(entry, built);
}

}  // namespace

std::vector<std::string> compiler_command() {
  std::vector<std::string> words;
  const char* cxx = std::getenv("CXX");
  std::istringstream in(cxx ? cxx : "");
  for (std::string w; in >> w;) words.push_back(w);
  if (words.empty()) words.push_back("c++");
  return words;
}

SimulatorBuild build_simulator(const std::string& system, const EmittedFiles& files, const std::string& main_source,
                               bool quiet, const std::vector<std::string>& libraries) {
  const std::vector<std::string> cxx = compiler_command();
  std::string key_material = command_line(cxx) + "\n" + compiler_identity(cxx) + "\n" + command_line(kFlags) + "\n" +
                             command_line(libraries) + "\n" + runtime_fingerprint() + "\n" + main_source;
  for (const auto& [path, content] : files) key_material += path + "\n" + content;

  SimulatorBuild result;
  std::string root;
  const std::optional<CacheLocation> location = cache_location();
  if (location && ensure_private_directory(location->path, !location->explicit_choice)) {
    root = location->path;
  } else {
    // No per-user place to keep it: a private directory for this run only, never a shared
    // fallback with a predictable name that another user could fill first.
    result.scratch = std::make_unique<TemporaryDirectory>("build");
    result.kept = false;
    root = result.scratch->path();
    if (!quiet)
      std::cerr << "pcdgen: note: no usable simulator cache ("
                << (location ? "cannot make " + location->path
                             : std::string("PCDGEN_CACHE_DIR, XDG_CACHE_HOME and "
                                           "HOME are unset"))
                << "): compiling in a private temporary directory, not kept; set PCDGEN_CACHE_DIR to keep it\n";
  }
  const std::string entry = root + "/" + system + "-" + content_hash(key_material);
  ensure_private_entry(entry);
  const EntryLock lock(entry, [&] {
    if (!quiet) std::cerr << "pcdgen: waiting for another pcdgen that is compiling " << entry << "\n";
  });
  result.binary = entry_binary(entry);
  CheckedBinary checked = open_checked_binary(entry);
  if (checked.fd) {
    result.executable = std::move(checked.fd);
    result.cached = true;
    return result;
  }
  if (!checked.problem.empty())
    std::cerr << "pcdgen: warning: the cached simulator " << result.binary << " is not used: " << checked.problem
              << "; rebuilding it\n";
  compile(entry, cxx, files, main_source, libraries, quiet);
  checked = open_checked_binary(entry);
  if (!checked.fd)
    throw std::runtime_error("the simulator just compiled into " + result.binary + " fails its check: " +
                             (checked.problem.empty() ? std::string("it is missing") : checked.problem));
  result.executable = std::move(checked.fd);
  return result;
}

}  // namespace pcdgen
