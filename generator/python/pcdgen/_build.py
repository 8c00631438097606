"""compile(): a generated system as a loaded Python extension module.

The spec is generated into a cache entry, a small translation unit (templates/
python_module.cpp.mustache) includes the generated header and runtime/pcdgen/python_binding.hpp,
and c++ compiles it (argument vector, no shell). The entry is named by a content hash of the
spec, the runtime headers, the template, the pcdgen binary, the compiler and the Python ABI, so a
second compile of the same spec is an import. Spec names never reach the C++ text or a command
unchecked: the system name is validated as the spec reader does (generator/spec), and the module
name is fixed, `pcdgen_ext_<hash>`.
"""

import fcntl
import hashlib
import importlib.util
import os
import re
import shutil
import stat
import subprocess
import sys
import sysconfig

from . import _cli, _locations

FLAGS = ["-O2", "-std=c++20", "-shared", "-fPIC", "-fvisibility=hidden", "-DNDEBUG"]
_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_]{0,63}$")


class CompileError(_cli.PcdgenError):
    """The compiler failed on the extension; `log` holds its output, `argv` the command."""

    def __init__(self, argv, log):
        self.argv = list(argv)
        self.log = log
        super().__init__("compiling the Python extension failed: %s\n%s" % (" ".join(argv), log))


def _compiler():
    # $CXX split at white space, no shell (as `pcdgen simulate` does, docs/cli.md).
    return (os.environ.get("CXX") or "").split() or ["c++"]


def _python_includes():
    import pybind11  # a missing pybind11 is an ImportError naming it

    return [pybind11.get_include(), sysconfig.get_paths()["include"]]


def _valid_system_name(name):
    # The spec reader's rule (name_problem in generator/spec/spec_reader.cpp), checked again here
    # because the name is pasted into C++ (`pcdgen_sys_<name>`, `#include "<name>/<name>.hpp"`).
    return bool(_NAME.match(name)) and "__" not in name and not name.endswith("_")


def default_cache_root():
    """$PCDGEN_CACHE_DIR/python, $XDG_CACHE_HOME/pcdgen/python, or ~/.cache/pcdgen/python."""
    env = os.environ.get("PCDGEN_CACHE_DIR")
    if env:
        return os.path.join(os.path.abspath(env), "python")
    xdg = os.environ.get("XDG_CACHE_HOME")
    if xdg and os.path.isabs(xdg):
        return os.path.join(xdg, "pcdgen", "python")
    return os.path.join(os.path.expanduser("~"), ".cache", "pcdgen", "python")


def _private_directory(path):
    # The module is imported (its code runs) from here: it must be the user's and not writable by
    # others, as the command line requires of its simulator cache.
    os.makedirs(path, mode=0o700, exist_ok=True)
    st = os.stat(path)
    if not stat.S_ISDIR(st.st_mode):
        raise _cli.PcdgenError("%s: error: not a directory" % path)
    if st.st_uid != os.getuid():
        raise _cli.PcdgenError("%s: error: unsafe build directory: it belongs to another user (uid %d, not %d)"
                               % (path, st.st_uid, os.getuid()))
    if st.st_mode & (stat.S_IWGRP | stat.S_IWOTH):
        raise _cli.PcdgenError("%s: error: unsafe build directory: it is group- or world-writable (mode %04o); "
                               "make it private (chmod 700)" % (path, stat.S_IMODE(st.st_mode)))


def _runtime_fingerprint(runtime):
    h = hashlib.sha256()
    directory = os.path.join(runtime, "pcdgen")
    for name in sorted(os.listdir(directory)):
        h.update(name.encode() + b"\n")
        with open(os.path.join(directory, name), "rb") as f:
            h.update(f.read())
    return h.hexdigest()


def _cache_key(spec_bytes, runtime, template, cxx, includes):
    binary = _locations.cli_binary()
    st = os.stat(binary)
    identity = subprocess.run(cxx + ["--version"], stdin=subprocess.DEVNULL, capture_output=True).stdout
    h = hashlib.sha256()
    for part in [b"pcdgen-python-1", spec_bytes, _runtime_fingerprint(runtime).encode(), template.encode(),
                 ("%s %d %d" % (binary, st.st_size, st.st_mtime_ns)).encode(), " ".join(cxx).encode(), identity,
                 " ".join(FLAGS + includes).encode(), sys.version.encode(),
                 (sysconfig.get_config_var("EXT_SUFFIX") or ".so").encode()]:
        h.update(hashlib.sha256(part).digest())
    return h.hexdigest()


def _build(spec_path, entry, module_name, template, runtime, cxx, includes, library):
    include = os.path.join(entry, "include")
    shutil.rmtree(include, ignore_errors=True)
    headers = _cli.generate(spec_path, include)
    systems = [d for d in os.listdir(include) if os.path.isdir(os.path.join(include, d))]
    if len(systems) != 1 or not _valid_system_name(systems[0]):
        raise _cli.PcdgenError("pcdgen generate wrote %r, not one system directory with a valid name" % headers)
    system = systems[0]
    source = template.replace("{{module}}", module_name).replace("{{system}}", system)
    source_path = os.path.join(entry, "module.cpp")
    with open(source_path, "w", encoding="utf-8") as f:
        f.write(source)
    built = "%s.tmp.%d" % (library, os.getpid())
    argv = cxx + FLAGS + ["-I" + runtime, "-I" + include, "-isystem", _locations.EIGEN_INCLUDE]
    for d in includes:
        argv += ["-isystem", d]
    argv += [source_path, "-o", built]
    r = subprocess.run(argv, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    log = r.stdout.decode("utf-8", "replace")
    with open(os.path.join(entry, "compile.log"), "w", encoding="utf-8") as f:
        f.write(log)
    if r.returncode != 0:
        if os.path.exists(built):
            os.remove(built)
        raise CompileError(argv, log)
    os.replace(built, library)


def compile(spec_path, build_dir=None):  # noqa: A001 - the API's name (issue 14)
    """The system of `spec_path` as a loaded extension module (docs/python.md).

    build_dir: where the cache entries go (default: default_cache_root()). Raises CliError for a
    spec the command line rejects, CompileError when the compiler fails."""
    spec_path = os.path.abspath(os.fspath(spec_path))
    with open(spec_path, "rb") as f:
        spec_bytes = f.read()
    runtime = os.path.abspath(_locations.runtime_directory())
    with open(os.path.join(_locations.template_directory(), "python_module.cpp.mustache"), encoding="utf-8") as f:
        template = f.read()
    cxx = _compiler()
    includes = _python_includes()
    module_name = "pcdgen_ext_" + _cache_key(spec_bytes, runtime, template, cxx, includes)[:24]
    if module_name in sys.modules:
        return sys.modules[module_name]
    root = os.path.abspath(os.fspath(build_dir)) if build_dir is not None else default_cache_root()
    _private_directory(root)
    entry = os.path.join(root, module_name)
    _private_directory(entry)
    library = os.path.join(entry, module_name + (sysconfig.get_config_var("EXT_SUFFIX") or ".so"))
    # One process builds an entry; others wait for it and then import what it built.
    with open(os.path.join(entry, "lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not os.path.isfile(library):
            try:
                _build(spec_path, entry, module_name, template, runtime, cxx, includes, library)
            except _cli.CliError:
                shutil.rmtree(entry, ignore_errors=True)  # a spec the command line rejects: nothing to keep
                raise
    spec = importlib.util.spec_from_file_location(module_name, library)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    sys.modules[module_name] = module
    return module
