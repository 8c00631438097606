#pragma once
// Named temporary files beside outputs: unguessable names, removed by a SIGINT/SIGTERM/SIGHUP
// handler while they exist, and stale ones (of a process that no longer exists, e.g. after
// kill -9) removed from a directory before pcdgen writes into it again. Preferred to these are
// anonymous O_TMPFILE files, which leave nothing behind at all; see atomic_file.cpp.
#include <string>

namespace pcdgen {

// ".pcdgen-<pid>-<16 random hex digits>.tmp": the pid lets a later run tell a stale one.
std::string temporary_name();

// While registered, (directory fd, name) is unlinked if a terminating signal arrives. Returns a
// slot for unregister_temporary (or -1 when every slot is taken: then only the RAII cleanup and
// the stale sweep remove it).
int register_temporary(int directory_fd, const std::string& name);
void unregister_temporary(int slot);

// Removes this user's regular files named as temporary_name() makes them whose process is gone.
void remove_stale_temporaries(int directory_fd);

}  // namespace pcdgen
