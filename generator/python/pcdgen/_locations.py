"""Where the pcdgen command line, the runtime headers and the templates are (docs/python.md,
"Where the package finds its parts").

The package runs three ways: from a source tree (PYTHONPATH=generator/python), installed by pip
(pyproject.toml: the runtime headers and templates are package data in pcdgen/_data), or
installed by `make install` (<prefix>/share/pcdgen/python). Each part is looked for in a fixed
order, the first found is used, and it is checked before it is used, since the binary is run and
the headers and templates become a module that compile() imports:

- an environment variable ($PCDGEN, $PCDGEN_RUNTIME_DIR, $PCDGEN_TEMPLATE_DIR, $PCDGEN_EIGEN_DIR)
  must be an absolute path to what it names, else LocationError: it is never ignored for the next
  place, which would run something the user did not choose;
- every path found, from the environment or not, is resolved (symbolic links followed) and must
  belong to the user or root and be writable by no one else, and so must every file below a
  runtime or template directory; every directory above must pass the build cache's rule for
  parents (_trust.parent_problem). What fails is refused with LocationError, never skipped.
"""

import os
import shutil
import stat
import sys

from . import _trust
from ._errors import PcdgenError

PACKAGE_DIR = os.path.dirname(os.path.abspath(__file__))
# A pip-installed package carries the runtime headers and templates here (setup.py puts them).
_DATA = os.path.join(PACKAGE_DIR, "_data")


class LocationError(PcdgenError):
    """The pcdgen binary, the runtime headers, the templates or Eigen cannot be used: not found, or
    found where someone else could replace them (the message names the path and why)."""


def _source_tree():
    """The checkout this package runs from (generator/python/pcdgen of it), or None when installed."""
    tree = os.path.dirname(os.path.dirname(os.path.dirname(PACKAGE_DIR)))
    markers = [os.path.join(tree, "generator", "python", "pcdgen", "__init__.py"),
               os.path.join(tree, "runtime", "pcdgen", "runtime.hpp"), os.path.join(tree, "CMakeLists.txt")]
    if os.path.isdir(_DATA) or not all(os.path.isfile(m) for m in markers):
        return None
    return tree


def install_prefix():
    """The prefix the package is installed in: <prefix> of `make install`'s
    <prefix>/share/pcdgen/python/pcdgen, else sys.prefix (the virtual environment pip installed into)."""
    share = os.path.join("share", "pcdgen", "python", "pcdgen")
    if PACKAGE_DIR.endswith(os.sep + share):
        return PACKAGE_DIR[:-len(share) - 1]
    return sys.prefix


def _from_environment(variable):
    """The absolute path in $variable, None when unset or empty; a relative one is refused (it would
    name another file in every working directory)."""
    value = os.environ.get(variable)
    if not value:
        return None
    if not os.path.isabs(value):
        raise LocationError("$%s = %r: error: not an absolute path (give the full path)" % (variable, value))
    return value


def _trusted(path, origin, kind):
    """`path` resolved, if it is a `kind` ("file" or "directory") that passes the rules above; else
    LocationError naming `origin` (where the path came from)."""
    real = os.path.realpath(path)
    try:
        st = os.stat(real)
    except OSError as e:
        raise LocationError("%s (%s): error: %s" % (path, origin, e.strerror)) from None
    expected = stat.S_ISREG(st.st_mode) if kind == "file" else stat.S_ISDIR(st.st_mode)
    if not expected:
        raise LocationError("%s (%s): error: it is not a %s" % (path, origin, "regular file" if kind == "file"
                                                                 else "directory"))
    problem = _trust.installed_problem(st)
    if problem:
        raise LocationError("%s (%s): error: unsafe: %s" % (real, origin, problem))
    above = _trust.parents_problem(real)
    if above:
        raise LocationError("%s (%s): error: unsafe: its parent %s: %s" % (real, origin, above[0], above[1]))
    return real


def _trusted_tree(path, origin, probe):
    """A runtime or template directory: trusted, holding `probe`, and every file and directory below
    it trusted too (compile() hashes and compiles all of them)."""
    real = _trusted(path, origin, "directory")
    if not os.path.isfile(os.path.join(real, probe)):
        raise LocationError("%s (%s): error: it has no %s" % (path, origin, probe))
    for top, dirs, files in os.walk(real):
        for name in dirs + files:
            entry = os.path.join(top, name)
            st = os.lstat(entry)
            if stat.S_ISLNK(st.st_mode):
                raise LocationError("%s (%s): error: unsafe: %s is a symbolic link" % (real, origin, entry))
            problem = _trust.installed_problem(st)
            if problem:
                raise LocationError("%s (%s): error: unsafe: %s: %s" % (real, origin, entry, problem))
    return real


def _executable(path, origin):
    real = _trusted(path, origin, "file")
    if not os.access(real, os.X_OK):
        raise LocationError("%s (%s): error: it is not executable" % (path, origin))
    return real


def cli_binary():
    """The pcdgen binary, resolved: $PCDGEN, else build/pcdgen of the source tree the package runs
    from, else <install prefix>/bin/pcdgen, else pcdgen on PATH; LocationError if none is found
    or the one found is unsafe."""
    env = _from_environment("PCDGEN")
    if env is not None:
        if not os.path.lexists(env):
            raise LocationError("cannot run the pcdgen command line: $PCDGEN = %s: No such file or directory" % env)
        return _executable(env, "$PCDGEN")
    tree = _source_tree()
    candidates = [] if tree is None else [(os.path.join(tree, "build", "pcdgen"), "the source tree's build")]
    candidates.append((os.path.join(install_prefix(), "bin", "pcdgen"), "the install prefix"))
    for path, origin in candidates:
        if os.path.lexists(path):
            return _executable(path, origin)
    found = shutil.which("pcdgen")
    if found:
        return _executable(os.path.abspath(found), "PATH")
    raise LocationError("cannot run the pcdgen command line: no pcdgen binary (looked for $PCDGEN, %s and PATH): "
                        "set PCDGEN to the built command line (build/pcdgen), or install it "
                        "(make install PREFIX=%s)" % (", ".join(p for p, _ in candidates), install_prefix()))


def _locate(variable, data, installed_relative, probe, source):
    env = _from_environment(variable)
    if env is not None:
        return _trusted_tree(env, "$" + variable, probe)
    packaged = os.path.join(_DATA, data)
    if os.path.isdir(_DATA):
        return _trusted_tree(packaged, "the package's data", probe)
    tree = _source_tree()
    try:
        binary_dir = os.path.dirname(cli_binary())
    except LocationError:
        binary_dir = None
    if binary_dir is not None:
        candidate = os.path.normpath(os.path.join(binary_dir, installed_relative))
        if os.path.exists(os.path.join(candidate, probe)):
            return _trusted_tree(candidate, "installed beside " + os.path.join(binary_dir, "pcdgen"), probe)
    if tree is not None:
        return _trusted_tree(os.path.join(tree, source), "the source tree", probe)
    raise LocationError("no %s: set %s (looked in the package, beside the pcdgen binary and in a source tree)"
                        % (probe, variable))


def runtime_directory():
    """The directory that holds pcdgen/runtime.hpp: $PCDGEN_RUNTIME_DIR, the package's data, the
    installed layout beside the binary (../include), or the source tree's runtime/."""
    return _locate("PCDGEN_RUNTIME_DIR", "runtime", os.path.join("..", "include"), os.path.join("pcdgen", "runtime.hpp"),
                   "runtime")


def template_directory():
    """The directory of the emitted sources' text: $PCDGEN_TEMPLATE_DIR, the package's data, the
    installed layout beside the binary (../share/pcdgen/templates), or the source tree's templates/."""
    return _locate("PCDGEN_TEMPLATE_DIR", "templates", os.path.join("..", "share", "pcdgen", "templates"),
                   "python_module.cpp.mustache", "templates")


def eigen_include_directory():
    """Eigen's include directory: $PCDGEN_EIGEN_DIR (checked, returned as given: the cache key holds
    the path), else /usr/include/eigen3. Read at each call, as the other locations, so that the
    cache key and the compiler always see the same one."""
    env = _from_environment("PCDGEN_EIGEN_DIR")
    if env is None:
        return "/usr/include/eigen3"
    _trusted(env, "$PCDGEN_EIGEN_DIR", "directory")
    return os.path.normpath(env)
