"""The cache of compiled extension modules: its directories, an entry's lock, and the record of
the module's bytes.

compile() imports (runs) what it finds here, so the rules are those of the command line's
simulator cache (generator/sim/simulator_cache.hpp), and one stronger:
- the cache root and each entry are the user's own and not group- or world-writable, made 0700
  whatever the umask, refused with CacheError otherwise (never "fixed" silently);
- every directory above the root, up to /, belongs to the user or to root and is not writable by
  others unless it is sticky like /tmp: a directory that another user can write to, anywhere on
  the way to an entry, lets that user rename the entry away and put their own in its place;
- the module's size and SHA-256 are recorded after a successful compile and checked on the open
  file before it is imported; that open file is what is imported (no window to swap it by name).
"""

import errno
import fcntl
import hashlib
import os
import shutil
import stat

from . import _cli, _trust

_RECORD = "module.sha256"
_OPEN_FLAGS = os.O_RDONLY | os.O_CLOEXEC | os.O_NOFOLLOW | os.O_NONBLOCK  # O_NONBLOCK: a FIFO never blocks


class CacheError(_cli.PcdgenError):
    """An unsafe or unusable build directory (the message names it and says why)."""


# The rules, shared with the locations of the binary, headers and templates (_trust).
_own_problem = _trust.own_problem
_parent_problem = _trust.parent_problem


def _refuse(path, problem, below=None):
    where = "" if below is None else " (a parent of %s)" % below
    raise CacheError("%s: error: unsafe build directory%s: %s" % (path, where, problem))


def _lstat_directory(path, below):
    try:
        st = os.lstat(path)
    except OSError as e:
        raise CacheError("%s: error: cannot use the build directory: %s" % (path, e.strerror)) from None
    if not stat.S_ISDIR(st.st_mode):  # a symbolic link here was swapped in after realpath resolved it
        _refuse(path, "it is not a directory" if not stat.S_ISLNK(st.st_mode) else "it changed while being checked",
                below)
    return st


def _check_parents(real, below):
    """Checks every directory from / down to `real` (a resolved path) by the parents' rule."""
    parts = [p for p in real.split("/") if p]
    for i in range(len(parts) + 1):
        path = "/" + "/".join(parts[:i])
        problem = _parent_problem(_lstat_directory(path, below))
        if problem:
            _refuse(path, problem, below)


def _make_directory(path, root):
    try:
        os.mkdir(path, 0o700)
    except FileExistsError:
        return  # made by someone else meanwhile: the checks that follow decide
    except OSError as e:
        raise CacheError("%s: error: cannot make the build directory: %s" % (root, e.strerror)) from None
    # The umask may have taken the owner's bits (umask 0277); nothing else is granted.
    fd = os.open(path, os.O_RDONLY | os.O_DIRECTORY | os.O_NOFOLLOW | os.O_CLOEXEC)
    try:
        os.fchmod(fd, 0o700)
    finally:
        os.close(fd)


def private_root(path):
    """Makes `path` (each missing directory 0700) and checks it and all above it; returns it
    resolved (no symbolic links), the path to use from then on. Raises CacheError."""
    path = os.path.abspath(path)
    missing, existing = [], path
    while not os.path.lexists(existing):
        missing.append(os.path.basename(existing))
        existing = os.path.dirname(existing)
    if missing:
        # Nothing is made inside a directory that is already unsafe.
        _check_parents(os.path.realpath(existing), path)
        for name in reversed(missing):
            existing = os.path.join(existing, name)
            _make_directory(existing, path)
    real = os.path.realpath(path)
    _check_parents(os.path.dirname(real), path)
    st = _lstat_directory(real, None)
    problem = _own_problem(st)
    if problem:
        _refuse(real, problem)
    return real


def _private_entry(entry):
    try:
        os.mkdir(entry, 0o700)
    except FileExistsError:
        pass
    except OSError as e:
        raise CacheError("%s: error: cannot make a build cache entry: %s" % (entry, e.strerror)) from None
    st = os.lstat(entry)
    if stat.S_ISLNK(st.st_mode):
        _refuse(entry, "the entry is a symbolic link")
    if not stat.S_ISDIR(st.st_mode):
        _refuse(entry, "the entry is not a directory")
    problem = _own_problem(st)
    if problem:
        _refuse(entry, problem)


class LockedEntry:
    """`with LockedEntry(root, name) as entry:` makes and checks the entry <root>/<name> and holds
    its lock (flock on <entry>/lock): one of several processes builds it, the others wait and
    then import. An entry removed while we waited (a failed build removes its entry) is made again,
    so a lock is never held on a file that is no longer the entry's."""

    def __init__(self, root, name):
        self.entry = os.path.join(root, name)
        self._fd = None

    def __enter__(self):
        path = os.path.join(self.entry, "lock")
        while True:
            _private_entry(self.entry)
            try:
                fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC | os.O_NOFOLLOW, 0o600)
            except OSError as e:
                raise CacheError("%s: error: cannot open the cache entry's lock: %s" % (path, e.strerror)) from None
            try:
                fcntl.flock(fd, fcntl.LOCK_EX)
                held = os.fstat(fd)
                try:
                    current = os.lstat(path)
                    same = (current.st_dev, current.st_ino) == (held.st_dev, held.st_ino)
                except FileNotFoundError:
                    same = False
            except BaseException:
                os.close(fd)
                raise
            if same:
                self._fd = fd
                return self.entry
            os.close(fd)

    def __exit__(self, *exc):
        os.close(self._fd)
        self._fd = None
        return False


def _digest(fd):
    h, size = hashlib.sha256(), 0
    while True:
        block = os.read(fd, 1 << 20)
        if not block:
            return h.hexdigest(), size
        h.update(block)
        size += len(block)


def _record_text(digest, size):
    return "sha256 %s %d\n" % (digest, size)


def _read_record(entry):
    try:
        fd = os.open(os.path.join(entry, _RECORD), _OPEN_FLAGS)
    except OSError:
        return None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode) or st.st_size > 4096:
            return None
        return os.read(fd, 4096).decode("ascii", "replace")
    finally:
        os.close(fd)


def checked_library(entry, library):
    """(fd, "") if `library` is the module recorded in the entry: a regular file of the user's,
    not writable by others, of the recorded size and SHA-256, opened read-only (fd is what to
    import). (None, problem) otherwise; problem is "" when there is no library yet."""
    try:
        fd = os.open(library, _OPEN_FLAGS)
    except FileNotFoundError:
        return None, ""
    except OSError as e:
        return None, "it is a symbolic link" if e.errno == errno.ELOOP else e.strerror
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            problem = "it is not a regular file"
        else:
            problem = _own_problem(st)
        record = None if problem else _read_record(entry)
        if not problem and record is None:
            problem = "it has no readable record of its hash (damaged, or made by an older pcdgen)"
        if not problem:
            digest, size = _digest(fd)
            if record != _record_text(digest, size):
                fields = record.split()
                recorded = fields[2] if len(fields) == 3 else "?"
                problem = ("it has %d bytes, %s were recorded (truncated or replaced)" % (size, recorded)
                           if recorded != str(size) else
                           "its content hash differs from the recorded one (replaced or damaged)")
    except BaseException:
        os.close(fd)
        raise
    if problem:
        os.close(fd)
        return None, problem
    return fd, ""


def install(entry, built, library):
    """Records `built` (a fresh compiler output in the locked entry) and renames it to `library`."""
    fd = os.open(built, _OPEN_FLAGS)
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            raise CacheError("%s: error: the compiler's output is not a regular file" % built)
        # The compiler made it under the umask (0775 under umask 002): the user's alone from now.
        os.fchmod(fd, 0o700)
        digest, size = _digest(fd)
    finally:
        os.close(fd)
    # The record first: a crash before the rename leaves an old module that no longer matches it,
    # which is rebuilt; never an unchecked module that is imported.
    record = os.path.join(entry, _RECORD)
    partial = "%s.tmp.%d" % (record, os.getpid())
    out = os.open(partial, os.O_WRONLY | os.O_CREAT | os.O_TRUNC | os.O_CLOEXEC | os.O_NOFOLLOW, 0o600)
    try:
        os.write(out, _record_text(digest, size).encode("ascii"))
        os.fsync(out)
    finally:
        os.close(out)
    os.replace(partial, record)
    os.replace(built, library)


def remove_build_files(entry):
    """Removes what an interrupted or killed build left in the (locked) entry: its temporary files
    (*.tmp.<pid>) and the spec's copy. Under the lock no other build is running, so they are stale."""
    shutil.rmtree(os.path.join(entry, "spec"), ignore_errors=True)
    for name in os.listdir(entry):
        if ".tmp." in name:
            try:
                os.remove(os.path.join(entry, name))
            except IsADirectoryError:
                shutil.rmtree(os.path.join(entry, name), ignore_errors=True)
            except FileNotFoundError:
                pass
