"""Whom a file or directory lets replace it: the rules behind every path pcdgen runs, compiles or
imports from (the build cache, _cache; the binary, runtime headers and templates, _locations).

Each function returns "" when the path may be trusted and otherwise says why not; the callers
refuse what fails and never "fix" it (no chmod of someone else's choice).
"""

import os
import stat


def writable_by_others(st):
    return bool(st.st_mode & (stat.S_IWGRP | stat.S_IWOTH))


def own_problem(st):
    """The rule for what is the user's alone (the cache directory and its entries; ownership_problem
    in generator/sim/simulator_cache.cpp)."""
    if st.st_uid != os.geteuid():
        return "it belongs to another user (uid %d, not %d)" % (st.st_uid, os.geteuid())
    if writable_by_others(st):
        return ("it is group- or world-writable (mode %04o), so other users could replace the modules compile() "
                "imports from it; make it private (chmod 700) or choose another build directory"
                % stat.S_IMODE(st.st_mode))
    return ""


def parent_problem(st):
    """The rule for a directory above: it may be root's (/, /home) and may be writable by all if it
    is sticky and root's or the user's (/tmp): there others cannot rename or remove what is not theirs."""
    if st.st_uid not in (os.geteuid(), 0):
        return "it belongs to another user (uid %d), who could replace what is below it" % st.st_uid
    if writable_by_others(st) and not st.st_mode & stat.S_ISVTX:
        return ("it is group- or world-writable (mode %04o) and not sticky, so other users could replace what is "
                "below it; make it private (chmod go-w) or choose a build directory elsewhere"
                % stat.S_IMODE(st.st_mode))
    return ""


def installed_problem(st):
    """The rule for what pcdgen runs or compiles but did not make (its binary, headers, templates):
    the user's or root's (a system install), and writable by no one else."""
    if st.st_uid not in (os.geteuid(), 0):
        return "it belongs to another user (uid %d, neither you nor root)" % st.st_uid
    if writable_by_others(st):
        return ("it is group- or world-writable (mode %04o), so other users could change what pcdgen runs or "
                "compiles; make it writable by its owner only (chmod go-w)" % stat.S_IMODE(st.st_mode))
    return ""


def parents_problem(real):
    """(directory, problem) for the first directory from / down to the parent of `real` (a
    resolved absolute path) that fails parent_problem, or None."""
    parts = [p for p in real.split("/") if p][:-1]
    for i in range(len(parts) + 1):
        path = "/" + "/".join(parts[:i])
        try:
            st = os.lstat(path)
        except OSError as e:
            return path, e.strerror
        if not stat.S_ISDIR(st.st_mode):
            return path, "it is not a directory (it changed while being checked)"
        problem = parent_problem(st)
        if problem:
            return path, problem
    return None
