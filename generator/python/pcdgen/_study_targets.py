"""What a robustness study's output file name names, decided by the command line's own rules
(docs/cli.md "Output files", generator/io/output_target.cpp), so that `pcdgen robustness` treats
a symbolic link, a FIFO or a hard link in its output directory as every other pcdgen command does:

  - nothing, or a regular file with one link: replaced atomically (a temporary beside it, renamed
    over it), keeping the file's permission bits (and, as root, its owner);
  - a symbolic link: followed, through every link, to the final file, which is then treated as
    above (the link stays a link; a dangling one creates its target); a link in a sticky
    world-writable directory that belongs to neither us nor the directory's owner is refused, as
    the kernel's fs.protected_symlinks does;
  - a character device or a FIFO: written in place, never renamed over;
  - /dev/stdout, /dev/stderr, /dev/fd/N, /proc/self/fd/N: that descriptor;
  - a directory, a block device, a socket, a regular file with several hard links: refused;
  - two names that are one file (not a device or a FIFO): refused.
"""

import os
import re
import stat

MAX_SYMLINK_HOPS = 40  # as the kernel's ELOOP limit


class TargetError(Exception):
    """An output name that pcdgen does not write to; the message is `path: error: reason`."""


class Target:
    """kind: "replace" (a temporary in `directory`, renamed to `name`), "in_place" (open_path
    opened for writing, no create, no truncate) or "descriptor" (fd). mode, uid, gid: of the
    file replaced, None for a new one. identity: (dev, ino, directory?, name) to find two names
    of one file."""

    def __init__(self, path, kind, **fields):
        self.path, self.kind = path, kind
        self.resolved = fields.get("resolved", path)
        self.directory = fields.get("directory")
        self.name = fields.get("name")
        self.open_path = fields.get("open_path")
        self.fd = fields.get("fd")
        self.mode = fields.get("mode")
        self.uid = fields.get("uid")
        self.gid = fields.get("gid")
        self.identity = fields.get("identity")


def _fail(path, reason):
    raise TargetError("%s: error: %s" % (path, reason))


def _parent(path):
    return os.path.dirname(path) or "."


def _descriptor_named(path):
    if path == "/dev/stdout":
        return 1
    if path == "/dev/stderr":
        return 2
    m = re.match(r"^(?:/dev/fd/|/proc/self/fd/)([0-9]{1,6})$", path)
    return int(m.group(1)) if m else None


def _descriptor_target(path, fd):
    import fcntl

    try:
        flags = fcntl.fcntl(fd, fcntl.F_GETFL)
    except OSError:
        _fail(path, "descriptor %d is not open" % fd)
    if flags & os.O_ACCMODE == os.O_RDONLY:
        _fail(path, "descriptor %d is not open for writing" % fd)
    st = os.fstat(fd)
    if stat.S_ISDIR(st.st_mode):
        _fail(path, "descriptor %d is a directory" % fd)
    return Target(path, "descriptor", fd=fd, identity=(st.st_dev, st.st_ino, False, None))


def _refuse_foreign_link(path, link, link_st):
    try:
        d = os.stat(_parent(link))
    except OSError:
        return
    shared = d.st_mode & stat.S_ISVTX and d.st_mode & stat.S_IWOTH
    if shared and link_st.st_uid != os.geteuid() and link_st.st_uid != d.st_uid:
        _fail(path, "the symbolic link %s in a shared sticky directory belongs to another user: not followed" % link)


def _non_directory_ancestor(path):
    p = os.path.dirname(path)
    while p:
        try:
            if not stat.S_ISDIR(os.stat(p).st_mode):
                return p
        except OSError:
            pass
        if p == os.path.dirname(p):
            break
        p = os.path.dirname(p)
    return "a parent"


def _check_directory(path, directory):
    try:
        st = os.stat(directory)
    except FileNotFoundError:
        _fail(path, "directory %s does not exist" % directory)
    except NotADirectoryError:
        _fail(path, "%s is not a directory" % _non_directory_ancestor(directory + "/."))
    except OSError as e:
        _fail(path, "directory %s: %s" % (directory, e.strerror or e))
    if not stat.S_ISDIR(st.st_mode):
        _fail(path, "%s is not a directory" % directory)
    return st


def resolve(path):
    """The Target of one output name (output_target.cpp's resolve_output_target)."""
    current, st = path, None
    for hops in range(MAX_SYMLINK_HOPS + 1):
        fd = _descriptor_named(current)
        if fd is not None:
            return _descriptor_target(path, fd)
        try:
            st = os.lstat(current)
        except FileNotFoundError:
            st = None
            break
        except NotADirectoryError:
            _fail(path, "%s is not a directory" % _non_directory_ancestor(current))
        except OSError as e:
            _fail(path, e.strerror or str(e))
        if not stat.S_ISLNK(st.st_mode):
            break
        if hops == MAX_SYMLINK_HOPS:
            _fail(path, "too many levels of symbolic links")
        _refuse_foreign_link(path, current, st)
        if current.startswith("/proc/"):
            # Another process's descriptor (its text is no path): only a device or a FIFO behind it.
            try:
                behind = os.stat(path)
            except OSError as e:
                _fail(path, e.strerror or str(e))
            if not (stat.S_ISCHR(behind.st_mode) or stat.S_ISFIFO(behind.st_mode)):
                _fail(path, "a link into /proc that is not a device or a FIFO: refusing")
            return Target(path, "in_place", resolved=current, open_path=path,
                          identity=(behind.st_dev, behind.st_ino, False, None))
        try:
            text = os.readlink(current)
        except OSError as e:
            _fail(path, "cannot read the symbolic link %s: %s" % (current, e.strerror or e))
        current = text if text.startswith("/") else os.path.join(_parent(current), text)

    directory, name = _parent(current), os.path.basename(current)
    where = "" if current == path else " (the symbolic link's target %s)" % current
    if st is None:
        d = _check_directory(path, directory)
        if name in ("", ".", ".."):
            _fail(path, "is not a file name" + where)
        return Target(path, "replace", resolved=current, directory=directory, name=name,
                      identity=(d.st_dev, d.st_ino, True, name))
    identity = (st.st_dev, st.st_ino, False, None)
    if stat.S_ISDIR(st.st_mode):
        _fail(path, "is a directory" + where)
    if stat.S_ISCHR(st.st_mode) or stat.S_ISFIFO(st.st_mode):
        return Target(path, "in_place", resolved=current, open_path=current, identity=identity)
    if stat.S_ISBLK(st.st_mode):
        _fail(path, "is a block device%s: refusing to write to it" % where)
    if stat.S_ISSOCK(st.st_mode):
        _fail(path, "is a socket%s: cannot write a file to it" % where)
    if not stat.S_ISREG(st.st_mode):
        _fail(path, "is not a regular file" + where)
    if st.st_nlink > 1:
        _fail(path, "has %d hard links%s: pcdgen neither splits them nor writes through them (not atomic); "
                    "remove it or write elsewhere" % (st.st_nlink, where))
    _check_directory(path, directory)
    return Target(path, "replace", resolved=current, directory=directory, name=name, mode=st.st_mode & 0o7777,
                  uid=st.st_uid, gid=st.st_gid, identity=identity)


def resolve_all(paths):
    """The Targets of a study's outputs, refusing two names of one file (but for devices and FIFOs,
    which take the contents one after the other)."""
    targets = []
    for path in paths:
        t = resolve(path)
        for earlier in targets:
            if earlier.identity == t.identity and (t.kind == "replace" or earlier.kind == "replace"):
                _fail(path, "is the same file as %s: each output needs a file of its own" % earlier.path)
        targets.append(t)
    return targets
