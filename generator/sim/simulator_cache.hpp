#pragma once
// The per-user cache of compiled simulators. pcdgen runs what it finds there, so an entry is
// trusted only when nobody else could have written it and it is the binary pcdgen built:
// - the cache directory and each entry are the user's own and not group- or world-writable
//   (made 0700; anything else is refused with an error, never "fixed" silently);
// - each entry records the content hash and size of its binary, checked on the open file
//   before use, and that same open file is what runs (no window to swap it by name);
// - an entry that fails the check (truncated, replaced, no record) is rebuilt, with a warning;
// - a lock file in the entry (flock) lets one of several concurrent cold runs compile while the
//   others wait and then use its result.
#include <functional>
#include <optional>
#include <string>

#include "io/unique_fd.hpp"

namespace pcdgen {

struct CacheLocation {
  std::string path;
  std::string origin;            // "PCDGEN_CACHE_DIR", "XDG_CACHE_HOME", "HOME" or "the password database"
  bool explicit_choice = false;  // PCDGEN_CACHE_DIR: failing to make it is an error, not a fallback
};

// $PCDGEN_CACHE_DIR if set and non-empty (made absolute), else $XDG_CACHE_HOME/pcdgen if that is
// an absolute path, else $HOME/.cache/pcdgen (HOME absolute), else <home from the password
// database>/.cache/pcdgen; nullopt if there is none. Never the working directory by default and
// never a shared directory.
std::optional<CacheLocation> cache_location();

// Makes `path` (and missing parents, each 0700) and checks it: a directory (a symbolic link to
// one is followed), owned by the effective user, not group- or world-writable. Throws OutputError
// naming the directory and the problem. Returns false, without throwing, if the directory cannot
// be made and `may_fail` is set.
bool ensure_private_directory(const std::string& path, bool may_fail = false);

// An entry directory inside a checked cache: made 0700 if missing; an existing one must be a real
// directory (not a symbolic link) with the same ownership and permissions. Throws OutputError.
void ensure_private_entry(const std::string& path);

// Holds the entry's lock (flock on <entry>/lock) while it lives. `waiting` is called once if
// another process holds it. Throws Interrupted on SIGINT/SIGTERM/SIGHUP while waiting.
class EntryLock {
 public:
  EntryLock(const std::string& entry, const std::function<void()>& waiting);

 private:
  UniqueFd fd_;
};

// The entry's binary, opened and checked against its record.
struct CheckedBinary {
  UniqueFd fd;          // valid: the binary is the one recorded, ready to run (fexecve)
  std::string problem;  // when fd is not valid: why (empty: there is no binary yet)
};
CheckedBinary open_checked_binary(const std::string& entry);

// Records `built` (a fresh compiler output inside the entry) and renames it to the entry's binary.
void install_binary(const std::string& entry, const std::string& built);

std::string entry_binary(const std::string& entry);  // <entry>/simulate

}  // namespace pcdgen
