#pragma once
// What an output path names, decided before anything is written (docs/cli.md, "Output files"):
// a regular file or nothing is replaced atomically beside its final location (symlinks are
// followed, so the link is kept); a character device or FIFO is written in place; -, /dev/stdout,
// /dev/fd/N and /proc/self/fd/N are the process's own descriptors; everything else (a directory,
// a block device, a socket, a file with several hard links, a missing directory) is refused with
// "path: error: reason".
#include <sys/types.h>

#include <string>
#include <vector>

namespace pcdgen {

enum class TargetKind {
  replace,     // a regular file or nothing: written to a temporary in `directory`, renamed to `name`
  in_place,    // a character device or FIFO: opened for writing (no create, no truncate), never replaced
  descriptor,  // the process's own open descriptor `fd` (/dev/stdout, /dev/fd/N, /proc/self/fd/N)
};

struct OutputTarget {
  std::string path;       // as given (for messages)
  std::string resolved;   // the file itself, after symbolic links
  std::string directory;  // replace: the directory of `resolved`
  std::string name;       // replace: the file name of `resolved` in `directory`
  std::string open_path;  // in_place: what to open
  TargetKind kind = TargetKind::replace;
  bool exists = false;
  mode_t mode = 0;  // of the existing file (replace keeps it)
  uid_t uid = 0;
  gid_t gid = 0;
  int fd = -1;  // descriptor
  // The file's identity: (device, inode) of the file, or of its directory with `name` when it
  // does not exist yet. Two targets with equal identities are the same file.
  dev_t dev = 0;
  ino_t ino = 0;
  bool identity_is_directory = false;
};

// What a missing directory on the way to an output is: an error, or made when the files are
// written (`analyze`, `design` and `simulate` make their output folders; the path to the nearest
// existing ancestor must then be free of anything that is not a directory).
enum class MissingDirectories { refuse, create };

// Throws OutputError when `path` cannot be an output.
OutputTarget resolve_output_target(const std::string& path, MissingDirectories missing = MissingDirectories::refuse);

// Resolves every path and refuses two naming the same file (by device and inode, so different
// spellings, symbolic and hard links are caught). Devices and FIFOs may be named twice: they get
// the contents one after the other.
std::vector<OutputTarget> resolve_output_targets(const std::vector<std::string>& paths,
                                                 MissingDirectories missing = MissingDirectories::refuse);

}  // namespace pcdgen
