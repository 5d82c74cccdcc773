#!/usr/bin/env python3
"""Generates the graindem.v1 Python stubs (messages and gRPC stubs) from proto/ with protoc and
the gRPC Python plugin (Debian: protobuf-compiler, protobuf-compiler-grpc). Used by setup.py
(`pip install clients/python`) and by the CMake target graindem_python, which also copies the
package sources (--with-package) so that <out> is a complete, importable package tree."""

import argparse
import glob
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def find_plugin():
    for name in ("grpc_python_plugin", "protoc-gen-grpc_python"):
        path = shutil.which(name)
        if path:
            return path
    sys.exit("generate_stubs: grpc_python_plugin not found (Debian: apt-get install "
             "protobuf-compiler-grpc)")


def generate(proto_dir, out_dir):
    protoc = shutil.which("protoc")
    if protoc is None:
        sys.exit("generate_stubs: protoc not found (Debian: apt-get install protobuf-compiler)")
    protos = sorted(glob.glob(os.path.join(proto_dir, "graindem", "v1", "*.proto")))
    if not protos:
        sys.exit(f"generate_stubs: no graindem/v1/*.proto under {proto_dir} (set "
                 "GRAINDEM_PROTO_DIR to the repository's proto/ folder)")
    os.makedirs(out_dir, exist_ok=True)
    subprocess.run([protoc, "-I", proto_dir, "--python_out", out_dir, "--grpc_python_out",
                    out_dir, "--plugin=protoc-gen-grpc_python=" + find_plugin(), *protos],
                   check=True)
    with open(os.path.join(out_dir, "graindem", "v1", "__init__.py"), "w") as f:
        f.write('"""graindem.v1: generated from proto/graindem/v1 at build time."""\n')


def copy_package(out_dir):
    dst = os.path.join(out_dir, "graindem")
    os.makedirs(dst, exist_ok=True)
    for src in glob.glob(os.path.join(HERE, "graindem", "*.py")):
        shutil.copy2(src, dst)


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--proto-dir", default=os.path.join(HERE, "..", "..", "proto"))
    p.add_argument("--out", required=True, help="folder that receives graindem/v1/*_pb2*.py")
    p.add_argument("--with-package", action="store_true", help="also copy graindem/*.py there")
    a = p.parse_args()
    generate(a.proto_dir, a.out)
    if a.with_package:
        copy_package(a.out)


if __name__ == "__main__":
    main()
