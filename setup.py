"""setuptools' part of pyproject.toml that a declaration cannot say: the package carries the
runtime headers and templates, which live outside generator/python (runtime/, templates/), as
package data in pcdgen/_data, where pcdgen._locations looks first in an installed package.

Nothing is written into the source tree: setuptools' build and egg-info directories go to a
private temporary directory (removed at exit), so neither the CMake build directory build/ nor
the package's folder gets setuptools' files, and no file of an earlier build can be packaged.
"""

import atexit
import os
import shutil
import tempfile

from setuptools import setup
from setuptools.command.build_py import build_py

TOP = os.path.dirname(os.path.abspath(__file__))
# (source folder, folder in the package, the files to carry)
DATA = [
    (os.path.join("runtime", "pcdgen"), os.path.join("_data", "runtime", "pcdgen"), (".hpp",)),
    ("runtime", os.path.join("_data", "runtime"), ("LICENSE",)),
    ("templates", os.path.join("_data", "templates"), (".mustache", "LICENSE")),
]


class build_py_with_data(build_py):  # noqa: N801 - setuptools' naming of commands
    def run(self):
        super().run()
        package = os.path.join(self.build_lib, "pcdgen")
        shutil.rmtree(os.path.join(package, "_data"), ignore_errors=True)
        for source, target, endings in DATA:
            os.makedirs(os.path.join(package, target), exist_ok=True)
            for name in sorted(os.listdir(os.path.join(TOP, source))):
                path = os.path.join(TOP, source, name)
                if os.path.isfile(path) and not os.path.islink(path) and name.endswith(endings):
                    self.copy_file(path, os.path.join(package, target, name), preserve_mode=False)


scratch = tempfile.mkdtemp(prefix="pcdgen-setuptools-")
atexit.register(shutil.rmtree, scratch, True)
setup(cmdclass={"build_py": build_py_with_data},
      options={"build": {"build_base": os.path.join(scratch, "build")},
               "egg_info": {"egg_base": scratch}})
