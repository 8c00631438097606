"""compile(): a generated system as a loaded Python extension module.

The spec is read once (at most 16 MiB, the command line's limit), and those bytes are what is
hashed and what is generated from: a private copy under the spec's own file name (the generated
header's stamp names it) goes to `pcdgen generate`, so a spec edited during compile(), or a pipe,
cannot put another system in this spec's entry. A small translation unit
(templates/python_module.cpp.mustache) includes the generated header and
runtime/pcdgen/python_binding.hpp, and c++ compiles it (argument vector, no shell). The entry is
named by a content hash of everything the build reads (spec, runtime headers, templates, Eigen,
pybind11, the pcdgen binary, the compiler, the flags, the Python ABI), so a second compile of the
same spec is an import, of the bytes recorded when it was built (_cache). A spec with a plant block
is compiled, when MuJoCo's header is installed, from templates/python_mujoco_module.cpp.mustache
with the block's header and -lmujoco, so that its simulate(plant="mujoco") runs MuJoCo. Spec names never reach
the C++ text or a command unchecked: the system name is validated as the spec reader does
(generator/spec), and the module name is fixed, `pcdgen_ext_<hash>`.
"""

import hashlib
import importlib.machinery
import importlib.util
import os
import re
import shutil
import sys
import sysconfig
import warnings

from . import _cache, _cli, _compiler, _locations, _run
from ._cache import CacheError
from ._compiler import CompileError

__all__ = ["CacheError", "CompileError", "SpecFileError", "compile", "default_cache_root"]

FLAGS = ["-O2", "-std=c++20", "-shared", "-fPIC", "-fvisibility=hidden", "-DNDEBUG"]
SPEC_LIMIT = 16 << 20  # bytes; the command line's spec-size limit (generator/spec/limits.hpp)
MUJOCO_HEADERS = ["/usr/include/mujoco/mujoco.h", "/usr/local/include/mujoco/mujoco.h"]  # Debian's libmujoco-dev
_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_]{0,63}$")
_binary_hashes = {}  # (path, device, inode, size, mtime, ctime) -> SHA-256: the binary is hashed once
_imported_fds = []   # see _import


class SpecFileError(_cli.PcdgenError):
    """compile() could not read the spec: missing, unreadable, a directory, or too large. `path` is the spec."""

    def __init__(self, path, problem):
        self.path = path
        super().__init__("%s: error: %s" % (path, problem))


def _python_includes():
    import pybind11  # a missing pybind11 is an ImportError naming it

    return [pybind11.get_include(), sysconfig.get_paths()["include"]]


def _mujoco_header():
    """MuJoCo's header and its bytes (its version is in them), or (None, b"")."""
    for path in MUJOCO_HEADERS:
        try:
            with open(path, "rb") as f:
                return path, f.read()
        except OSError:
            continue
    return None, b""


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


def _read_spec(path):
    """The spec's bytes, read once and bounded as the command line reads them (read_spec_file):
    /dev/zero or an endless pipe is refused, not read until memory runs out."""
    if os.path.isdir(path):
        raise SpecFileError(path, "this is a directory, not a spec file")
    try:
        fd = os.open(path, os.O_RDONLY | os.O_CLOEXEC)
    except OSError as e:
        raise SpecFileError(path, "cannot open the spec file: %s" % e.strerror) from None
    chunks, size = [], 0
    try:
        while size <= SPEC_LIMIT:
            block = os.read(fd, min(1 << 20, SPEC_LIMIT + 1 - size))
            if not block:
                break
            chunks.append(block)
            size += len(block)
    except OSError as e:
        raise SpecFileError(path, "cannot read the spec file: %s" % e.strerror) from None
    finally:
        os.close(fd)
    if size > SPEC_LIMIT:
        raise SpecFileError(path, "the spec file is larger than %d MiB (the command line's spec-size limit)"
                            % (SPEC_LIMIT >> 20))
    return b"".join(chunks)


def _tree_fingerprint(directory):
    # Every regular file below `directory`, by relative name and content.
    h = hashlib.sha256()
    for top, dirs, files in os.walk(directory):
        dirs.sort()
        for name in sorted(files):
            path = os.path.join(top, name)
            h.update(os.path.relpath(path, directory).encode() + b"\n")
            with open(path, "rb") as f:
                h.update(hashlib.sha256(f.read()).digest())
    return h.hexdigest().encode()


def _binary_fingerprint(path):
    # The generated header is the binary's work: its content, not its name or date, is the key.
    # Hashed once per process while the file is unchanged.
    try:
        fd = os.open(path, os.O_RDONLY | os.O_CLOEXEC)
    except OSError as e:
        raise _cli.PcdgenError("%s: error: cannot read the pcdgen binary: %s" % (path, e.strerror)) from None
    try:
        st = os.fstat(fd)
        memo = (path, st.st_dev, st.st_ino, st.st_size, st.st_mtime_ns, st.st_ctime_ns)
        if memo not in _binary_hashes:
            h = hashlib.sha256()
            while True:
                block = os.read(fd, 1 << 20)
                if not block:
                    break
                h.update(block)
            _binary_hashes[memo] = h.hexdigest()
        return _binary_hashes[memo].encode()
    finally:
        os.close(fd)


def _eigen_fingerprint(eigen):
    try:
        with open(os.path.join(eigen, "Eigen", "src", "Core", "util", "Macros.h"), "rb") as f:
            version = f.read()  # EIGEN_WORLD/MAJOR/MINOR_VERSION
    except OSError:
        version = b"(no Eigen/src/Core/util/Macros.h)"
    return eigen.encode() + b"\n" + version


def _cache_key(spec_name, spec_bytes, runtime, templates, cxx, includes, eigen, mujoco):
    import pybind11

    # The spec's name, not its folder: the same bytes elsewhere (a study's workers write them to a
    # file of their own) are the same module; where its MJCF is found is set at each compile().
    parts = [b"pcdgen-python-3", spec_name.encode(), spec_bytes, mujoco, _tree_fingerprint(os.path.join(runtime, "pcdgen")),
             _tree_fingerprint(templates), _binary_fingerprint(_locations.cli_binary()), " ".join(cxx).encode(),
             _compiler.identity(cxx), " ".join(FLAGS + includes).encode(), _eigen_fingerprint(eigen),
             pybind11.__version__.encode(), sys.version.encode(),
             (sysconfig.get_config_var("EXT_SUFFIX") or ".so").encode()]
    h = hashlib.sha256()
    for part in parts:
        h.update(hashlib.sha256(part).digest())
    return h.hexdigest()


def _write_new(path, data):
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_CLOEXEC | os.O_NOFOLLOW, 0o600)
    try:
        view = memoryview(data)
        while view:
            view = view[os.write(fd, view):]
    finally:
        os.close(fd)


def _escape_control(text):
    # As escape_control in generator/spec/diagnostic.cpp.
    named = {"\n": "\\n", "\r": "\\r", "\t": "\\t"}
    return "".join(c if ord(c) >= 0x20 and ord(c) != 0x7F else named.get(c, "\\x%02x" % ord(c)) for c in text)


def _generate(spec_path, spec_bytes, entry, include, mujoco_plant):
    # The hashed bytes, not the path: `pcdgen generate` reads this copy, under the spec's name.
    copy_dir = os.path.join(entry, "spec")
    os.mkdir(copy_dir, 0o700)
    copy = os.path.join(copy_dir, os.path.basename(spec_path))
    try:
        _write_new(copy, spec_bytes)
        return _cli.generate(copy, include, mujoco_plant=mujoco_plant)
    except _cli.CliError as e:
        # The command line names the file it read; the caller's is the spec they gave. Its
        # diagnostics spell control characters as escapes (escape_control, generator/spec).
        stderr = e.stderr.replace(_escape_control(copy), _escape_control(spec_path)).replace(copy, spec_path)
        raise _cli.CliError(e.argv, e.returncode, stderr) from None
    finally:
        shutil.rmtree(copy_dir, ignore_errors=True)


def _build(spec_path, spec_bytes, entry, module_name, templates, runtime, cxx, includes, eigen, library):
    _cache.remove_build_files(entry)
    include = os.path.join(entry, "include")
    if os.path.islink(include):  # rmtree refuses a link, and generate would write through it
        os.remove(include)
    shutil.rmtree(include, ignore_errors=True)
    mujoco = templates.get("mujoco") is not None
    # The block's header is written whenever the spec has one: without MuJoCo it is not compiled,
    # but says (to compile()) that simulate(plant="mujoco") lacks MuJoCo, not the block.
    headers = _generate(spec_path, spec_bytes, entry, include, True)
    systems = [d for d in os.listdir(include) if os.path.isdir(os.path.join(include, d))]
    if len(systems) != 1 or not _valid_system_name(systems[0]):
        raise _cli.PcdgenError("pcdgen generate wrote %r, not one system directory with a valid name" % headers)
    system = systems[0]
    plant = mujoco and os.path.isfile(os.path.join(include, system, system + "_mujoco_plant.hpp"))
    template = templates["mujoco" if plant else "plain"]
    source = template.replace("{{module}}", module_name).replace("{{system}}", system)
    source_path = os.path.join(entry, "module.cpp")
    if os.path.lexists(source_path):
        os.remove(source_path)
    _write_new(source_path, source.encode("utf-8"))
    built = "%s.tmp.%d" % (library, os.getpid())
    argv = cxx + FLAGS + ["-I" + runtime, "-I" + include, "-isystem", eigen]
    for d in includes:
        argv += ["-isystem", d]
    argv += [source_path, "-o", built] + (["-lmujoco"] if plant else [])
    log_path = os.path.join(entry, "compile.log")
    try:
        status = _compiler.run(cxx, argv, log_path)
        if status != 0:
            with open(log_path, "rb") as f:
                log = f.read(1 << 20).decode("utf-8", "replace")
            raise _compiler.failed(argv, log)
        _cache.install(entry, built, library)
    finally:
        if os.path.lexists(built):
            os.remove(built)


def _import(module_name, fd, library):
    # The checked descriptor is what is imported, by its /proc name: the file whose hash was
    # checked, whatever happens to the entry's name meanwhile. The descriptor stays open for good:
    # the dynamic loader knows a loaded library by its name, and a reused descriptor number would
    # make a later import return this library.
    _imported_fds.append(fd)
    path = "/proc/self/fd/%d" % fd
    if not os.path.exists(path):
        raise CacheError("%s: error: cannot import the checked module: %s is missing (is /proc mounted?)"
                         % (library, path))
    loader = importlib.machinery.ExtensionFileLoader(module_name, path)
    spec = importlib.util.spec_from_file_location(module_name, path, loader=loader)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    module.__file__ = library  # where its bytes are, for the user
    return module


def compile(spec_path, build_dir=None):  # noqa: A001 - the API's documented name
    """The system of `spec_path` as a loaded extension module (docs/python.md).

    build_dir: where the cache entries go (default: default_cache_root()). Raises SpecFileError
    for a spec it cannot read, CliError for a spec the command line rejects, CompileError when
    the compiler fails or cannot run, CacheError for an unsafe build directory."""
    spec_path = os.path.abspath(os.fspath(spec_path))
    spec_bytes = _read_spec(spec_path)
    runtime = os.path.abspath(_locations.runtime_directory())
    templates = os.path.abspath(_locations.template_directory())
    mujoco_header, mujoco_bytes = _mujoco_header()
    sources = {"plain": "python_module.cpp.mustache"}
    if mujoco_header:
        sources["mujoco"] = "python_mujoco_module.cpp.mustache"
    module_templates = {}
    for kind, name in sources.items():
        template_path = os.path.join(templates, name)
        try:
            with open(template_path, encoding="utf-8") as f:
                module_templates[kind] = f.read()
        except (OSError, UnicodeDecodeError) as e:
            raise _cli.PcdgenError("%s: error: cannot read the module's template: %s"
                                   % (template_path, getattr(e, "strerror", None) or e)) from None
    cxx = _compiler.words()
    includes = _python_includes()
    eigen = _locations.eigen_include_directory()
    key = _cache_key(os.path.basename(spec_path), spec_bytes, runtime, templates, cxx, includes, eigen, mujoco_bytes)
    module_name = "pcdgen_ext_" + key[:24]
    if module_name in sys.modules:
        module = sys.modules[module_name]
        module._set_spec_file(spec_path, module._mujoco_missing)
        module._spec_file = spec_path
        return module
    root = _cache.private_root(os.fspath(build_dir) if build_dir is not None else default_cache_root())
    library = module_name + (sysconfig.get_config_var("EXT_SUFFIX") or ".so")
    with _compiler.terminating_as_exception(), _cache.LockedEntry(root, module_name) as entry:
        library = os.path.join(entry, library)
        fd, problem = _cache.checked_library(entry, library)
        if fd is None:
            if problem:
                warnings.warn("%s: the cached module is not used: %s; rebuilding it" % (library, problem),
                              RuntimeWarning, stacklevel=2)
            try:
                _build(spec_path, spec_bytes, entry, module_name, module_templates, runtime, cxx, includes, eigen,
                       library)
            except BaseException:
                # A rejected spec, a failed compile, an interrupt: no half-built entry stays.
                shutil.rmtree(entry, ignore_errors=True)
                raise
            fd, problem = _cache.checked_library(entry, library)
            if fd is None:
                raise CacheError("%s: error: the module just compiled fails its check: %s"
                                 % (library, problem or "it is missing"))
        module = _import(module_name, fd, library)
    # Where simulate(plant="mujoco") finds the MJCF; without MuJoCo's header, why it cannot run.
    # The folder is the one of the latest compile() of these bytes (one module per process).
    block = os.path.join(os.path.dirname(library), "include", module.name, module.name + "_mujoco_plant.hpp")
    module._mujoco_missing = "" if mujoco_header or not os.path.isfile(block) else (
        "plant='mujoco' needs MuJoCo, whose header (%s) is not installed (Debian: libmujoco-dev)"
        % " or ".join(MUJOCO_HEADERS))
    module._set_spec_file(spec_path, module._mujoco_missing)
    module._spec_bytes, module._spec_name, module._spec_file = spec_bytes, os.path.basename(spec_path), spec_path
    module._clearance_names = None  # not yet asked (_clearance)
    _run.attach(module)  # simulate() returns a Run (a dict with plot())
    sys.modules[module_name] = module
    return module

