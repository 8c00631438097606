"""Where the pcdgen command line, the runtime headers and the templates are.

The same rules as the command line's own (generator/io/install_paths.cpp): an environment
variable first, then the installed layout beside the binary, then this source tree.
"""

import os
import shutil

_SOURCE_TREE = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))


def cli_binary():
    """The pcdgen binary: $PCDGEN, else build/pcdgen of this source tree, else pcdgen on PATH."""
    env = os.environ.get("PCDGEN")
    if env:
        return os.path.abspath(env)
    built = os.path.join(_SOURCE_TREE, "build", "pcdgen")
    if os.access(built, os.X_OK):
        return built
    found = shutil.which("pcdgen")
    if found:
        return os.path.abspath(found)
    raise FileNotFoundError("pcdgen: no pcdgen binary: set PCDGEN to the built command line (build/pcdgen)")


def _locate(variable, installed_relative, probe, source):
    env = os.environ.get(variable)
    if env:
        return os.path.abspath(env)
    try:
        binary_dir = os.path.dirname(os.path.realpath(cli_binary()))
        candidate = os.path.normpath(os.path.join(binary_dir, installed_relative))
        if os.path.exists(os.path.join(candidate, probe)):
            return candidate
    except FileNotFoundError:
        pass
    return source


def runtime_directory():
    """The directory that holds pcdgen/runtime.hpp ($PCDGEN_RUNTIME_DIR, installed, or runtime/)."""
    return _locate("PCDGEN_RUNTIME_DIR", os.path.join("..", "include"), os.path.join("pcdgen", "runtime.hpp"),
                   os.path.join(_SOURCE_TREE, "runtime"))


def template_directory():
    """The directory of the emitted sources' text ($PCDGEN_TEMPLATE_DIR, installed, or templates/)."""
    return _locate("PCDGEN_TEMPLATE_DIR", os.path.join("..", "share", "pcdgen", "templates"),
                   "python_module.cpp.mustache", os.path.join(_SOURCE_TREE, "templates"))


def eigen_include_directory():
    """Eigen's include directory: $PCDGEN_EIGEN_DIR, else /usr/include/eigen3 (read at each call,
    as the other locations, so that the cache key and the compiler always see the same one)."""
    return os.path.abspath(os.environ.get("PCDGEN_EIGEN_DIR") or "/usr/include/eigen3")
