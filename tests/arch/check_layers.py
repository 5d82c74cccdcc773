#!/usr/bin/env python3
"""Fails on an #include that goes against the layer arrows (docs/architecture.md).

Each folder may include only itself and the folders listed for it; a folder not listed here
(tests/, bench/) may include anything. Run: check_layers.py [repository root]. Exit 1 with one
line per offending include, 0 when every include follows the arrows.
"""
import pathlib
import re
import sys

ENGINE_BELOW = {
    "engine/core": [],
    "engine/geometry": ["engine/core"],
    "engine/shape": ["engine/core", "engine/geometry"],
    "engine/physics": ["engine/core", "engine/geometry"],
    "engine/analysis": ["engine/core", "engine/geometry", "engine/physics"],
    "engine/scenes": ["engine/core", "engine/geometry", "engine/physics", "engine/analysis",
                      "engine/shape"],
    "engine/io": ["engine/core", "engine/geometry", "engine/physics", "engine/analysis",
                  "engine/scenes", "engine/shape"],
    "engine/imaging": ["engine/core", "engine/geometry", "engine/shape", "engine/io"],
}
ENGINE = list(ENGINE_BELOW)
PROTO = ["graindem/v1"]

# Folder → what it may include besides itself. Files directly in server/ are the services; of
# them only graindemd's main.cc sits above server/http (which uses the job manager).
ALLOWED = dict(ENGINE_BELOW)
ALLOWED.update({
    "server/jobs": ENGINE + PROTO,
    "server/store": ENGINE + PROTO,
    "server": ENGINE + PROTO + ["server/jobs", "server/store"],
    "server/http": ENGINE + PROTO + ["server", "server/jobs", "server/store"],
    # The client: the engine, the proto ↔ engine mappings and job runners of server/jobs (its
    # local mode), and the digest it checks fetched files with; no other server part.
    "client": ENGINE + PROTO + ["server/jobs", "server/sha256.h", "client/report"],
    # The report (write_report.h is what the command calls) reads files through engine/io.
    "client/report": ENGINE,
})

# The client reads result files only through the engine/io readers: no HDF5 in client/.
NO_HDF5 = ["client", "client/report"]
HDF5_INCLUDE = re.compile(r'^\s*#\s*include\s+[<"](H5Cpp\.h|hdf5\.h|engine/io/h5\.h)[>"]')

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def folder_of(include: str) -> str:
    return include.rsplit("/", 1)[0] if "/" in include else ""


ABOVE_ALL = {"server/main.cc": ["server/http"]}


def allowed(source_folder: str, include: str, source_file: str = "") -> bool:
    target = folder_of(include)
    if target == source_folder:
        return True
    if target in ABOVE_ALL.get(source_file, []):
        return True
    for ok in ALLOWED[source_folder]:
        if include == ok or target == ok:
            return True
    return False


def main() -> int:
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
    problems = []
    files = 0
    for folder in ALLOWED:
        base = root / folder
        if not base.is_dir():
            problems.append(f"{folder}: no such folder (update tests/arch/check_layers.py)")
            continue
        for path in sorted(base.iterdir()):
            if path.suffix not in (".h", ".cc") or not path.is_file():
                continue
            files += 1
            for number, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
                if folder in NO_HDF5 and HDF5_INCLUDE.match(line):
                    problems.append(f"{path.relative_to(root)}:{number}: {folder} reads files "
                                    f"through the engine/io readers, not HDF5 "
                                    f"({line.strip()})")
                m = INCLUDE.match(line)
                if m is None:
                    continue
                include = m.group(1)
                # Only the project's own folders are layered (generated headers: graindem/v1).
                if not include.split("/", 1)[0] in ("engine", "server", "client", "graindem"):
                    continue
                if not allowed(folder, include, f"{folder}/{path.name}"):
                    problems.append(f"{path.relative_to(root)}:{number}: {folder} must not "
                                    f"include {include}")
    # Each engine layer's library compiles only its own folder's sources.
    for cmake in sorted((root / "engine").rglob("CMakeLists.txt")):
        for number, line in enumerate(cmake.read_text().splitlines(), 1):
            if "../" in line.split("#", 1)[0]:
                problems.append(f"{cmake.relative_to(root)}:{number}: compiles another "
                                f"folder's source ({line.strip()})")
    for p in problems:
        print(p)
    print(f"{files} files checked against the layer arrows: "
          f"{len(problems)} problem{'s' if len(problems) != 1 else ''}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
