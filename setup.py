"""Builds the Python module vpc with CMake for `pip install .` (pyproject.toml).

The extension vpc._vpc is the CMake target vpc_python: this file configures the project in
Release with only the module and the apps it links (no tests, examples or benchmarks), builds that
target on every core, and copies the module into the wheel beside python/vpc/__init__.py. Set
VPC_BUILD_DIR to an already configured build folder (e.g. build/release) to build there instead.
"""

import os
import re
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = os.path.dirname(os.path.abspath(__file__))


def project_version():
    with open(os.path.join(ROOT, "CMakeLists.txt")) as f:
        match = re.search(r"project\(vpc VERSION (\d+\.\d+\.\d+)", f.read())
    if not match:
        raise RuntimeError("CMakeLists.txt: no `project(vpc VERSION x.y.z`")
    return match.group(1)


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build_dir = os.environ.get("VPC_BUILD_DIR") or os.path.join(self.build_temp, "cmake")
        if not os.path.exists(os.path.join(build_dir, "CMakeCache.txt")):
            subprocess.check_call([
                "cmake", "-S", ROOT, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release",
                "-DVPC_BUILD_TESTS=OFF", "-DVPC_BUILD_EXAMPLES=OFF", "-DVPC_BUILD_BENCHMARKS=OFF",
                "-DVPC_BUILD_PYTHON=ON", f"-DPython3_EXECUTABLE={sys.executable}"])
        subprocess.check_call(["cmake", "--build", build_dir, "--target", "vpc_python",
                               "--parallel", str(os.cpu_count() or 1)])
        package = os.path.join(build_dir, "python", "vpc")
        built = [f for f in os.listdir(package) if f.startswith("_vpc.") and f.endswith(".so")]
        if len(built) != 1:
            raise RuntimeError(f"{package}: expected one _vpc.*.so, found {built}")
        target = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        shutil.copyfile(os.path.join(package, built[0]), target)


os.makedirs(os.path.join(ROOT, "build", "setuptools"), exist_ok=True)  # setup.cfg's egg_base
setup(
    version=project_version(),
    packages=["vpc"],
    package_dir={"vpc": "python/vpc"},
    ext_modules=[Extension("vpc._vpc", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    zip_safe=False,
)
