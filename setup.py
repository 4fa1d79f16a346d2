"""Builds flatflight's Python module with the project's own CMake build (see pyproject.toml)."""

import os
import pathlib
import shlex
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).parent.resolve()


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = pathlib.Path(self.build_temp).resolve() / "cmake"
        prefix = os.environ.get("FLATFLIGHT_PREFIX")
        if prefix:
            # The module alone, against the C++ libraries that `cmake --install` put in prefix.
            source = [str(ROOT / "python"), f"-DCMAKE_PREFIX_PATH={prefix}"]
        else:
            source = [str(ROOT), "-DFLATFLIGHT_BUILD_PYTHON=ON", "-DFLATFLIGHT_BUILD_TESTS=OFF",
                      "-DFLATFLIGHT_BUILD_APP=OFF", "-DFLATFLIGHT_BUILD_BENCHMARKS=OFF"]
        subprocess.check_call(
            ["cmake", "-S"] + source + ["-B", str(build), "-G", "Ninja",
                                        "-DCMAKE_BUILD_TYPE=Release",
                                        f"-DFLATFLIGHT_PYTHON={sys.executable}"]
            # More CMake arguments, after these (a later -D wins): a compiler, flags.
            + shlex.split(os.environ.get("FLATFLIGHT_CMAKE_ARGS", "")))
        subprocess.check_call(["cmake", "--build", str(build), "--target", "_flatflight",
                               "-j", str(os.cpu_count() or 2)])
        built = next((build / "python" / "flatflight").glob("_flatflight*.so"))
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(built, target)


setup(ext_modules=[Extension("flatflight._flatflight", sources=[])],
      cmdclass={"build_ext": CMakeBuild})
