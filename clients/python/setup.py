"""`pip install clients/python` (offline): the graindem package, with its graindem.v1 stubs
generated from ../../proto (or $GRAINDEM_PROTO_DIR) by protoc and grpc_python_plugin while it
builds. Needs Debian's protobuf-compiler, protobuf-compiler-grpc, python3-grpcio,
python3-protobuf, python3-h5py, python3-numpy and python3-pandas (deploy/install-deps.sh)."""

import os
import re

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = os.path.dirname(os.path.abspath(__file__))


class BuildWithStubs(build_py):
    def run(self):
        super().run()
        import sys
        sys.path.insert(0, HERE)
        import generate_stubs
        proto = os.environ.get("GRAINDEM_PROTO_DIR", os.path.join(HERE, "..", "..", "proto"))
        generate_stubs.generate(proto, self.build_lib)


with open(os.path.join(HERE, "graindem", "_version.py"), encoding="utf-8") as f:
    version = re.search(r'__version__ = "([^"]+)"', f.read()).group(1)

setup(
    name="graindem",
    version=version,
    description="Client of the graindemd DEM service (graindem.v1 API) and readers of its "
                "HDF5 result files",
    packages=["graindem"],
    py_modules=[],
    python_requires=">=3.9",
    # No install_requires: the dependencies are Debian packages (deploy/install-deps.sh), and
    # Debian's h5py carries no pip metadata, so pip could not see it installed.
    cmdclass={"build_py": BuildWithStubs},
)
