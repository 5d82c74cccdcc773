#!/usr/bin/env python3
"""Lints deploy/Dockerfile without a container engine.

Usage: check_dockerfile.py DOCKERFILE INSTALL_DEPS_SH BINARY...

Checks:
  * two stages: `debian:12 AS build` and `debian:12-slim AS runtime`;
  * every package of the build stage is in deploy/install-deps.sh (one list of build deps);
  * the runtime stage installs no -dev package, and every runtime package is a shared library
    that the build stage's packages depend on (their Depends closure, read from the dpkg
    database), i.e. the runtime libraries correspond to the -dev packages;
  * every shared library the given binaries need (ELF NEEDED entries) is provided by a runtime
    package, or by the base image's essential packages (libc6, libgcc-s1);
  * a non-root USER, the data directory as a VOLUME, a HEALTHCHECK with graindem-health, the
    ENTRYPOINT runs graindemd with the installed config.
Prints one line per problem and exits 1 if there is any.
"""
import os
import re
import subprocess
import sys

BASE_ESSENTIAL = {"libc6", "libgcc-s1"}


def stages(path):
    """[(from_line, [instructions])] with line continuations joined and comments dropped."""
    text = open(path, encoding="utf-8").read()
    lines, cur = [], ""
    for raw in text.splitlines():
        if raw.strip().startswith("#") and not cur:
            continue
        if raw.rstrip().endswith("\\"):
            cur += raw.rstrip()[:-1] + " "
            continue
        cur += raw
        if cur.strip():
            lines.append(cur.strip())
        cur = ""
    out = []
    for line in lines:
        if line.upper().startswith("FROM "):
            out.append((line, []))
        elif out:
            out[-1][1].append(line)
    return out


def apt_packages(instructions):
    pkgs = []
    for ins in instructions:
        if not ins.upper().startswith("RUN "):
            continue
        for m in re.finditer(r"apt-get install ([^&;]*)", ins):
            pkgs += [t for t in m.group(1).split() if not t.startswith("-")]
    return pkgs


def install_deps_packages(path):
    text = open(path, encoding="utf-8").read()
    m = re.search(r"PACKAGES=\((.*?)\)", text, re.S)
    if not m:
        return set()
    return {t for line in m.group(1).splitlines() for t in line.split("#")[0].split()}


def dpkg_status():
    """package → [dependency package names] of every installed package."""
    deps, name = {}, None
    with open("/var/lib/dpkg/status", encoding="utf-8", errors="replace") as f:
        for line in f:
            if line.startswith("Package: "):
                name = line.split()[1]
                deps.setdefault(name, [])
            elif line.startswith(("Depends: ", "Pre-Depends: ")) and name:
                for alt in line.split(":", 1)[1].split(","):
                    for choice in alt.split("|"):
                        dep = choice.strip().split()[0].split(":")[0] if choice.strip() else ""
                        if dep:
                            deps[name].append(dep)
    return deps


def closure(roots, deps):
    seen, todo = set(), list(roots)
    while todo:
        p = todo.pop()
        if p in seen:
            continue
        seen.add(p)
        todo += deps.get(p, [])
    return seen


def owners(paths):
    """path → Debian package, with one dpkg -S call (dpkg -S is slow per call)."""
    if not paths:
        return {}
    r = subprocess.run(["dpkg", "-S", *sorted(paths)], capture_output=True, text=True)
    out = {}
    for line in r.stdout.splitlines():
        pkg, _, path = line.partition(": ")
        out[path.strip()] = pkg.split(":")[0].split(",")[0]
    return out


def needed_packages(binaries, problems):
    wanted = {}  # soname → (binary, real path)
    for b in binaries:
        dyn = subprocess.run(["objdump", "-p", b], capture_output=True, text=True, check=True).stdout
        ldd = subprocess.run(["ldd", b], capture_output=True, text=True, check=True).stdout
        where = dict(re.findall(r"^\s*(\S+) => (\S+)", ldd, re.M))
        for so in re.findall(r"NEEDED\s+(\S+)", dyn):
            if so not in where:
                problems.append(f"{b}: cannot resolve {so}")
                continue
            wanted[so] = (b, os.path.realpath(where[so]))
    # Debian 12 is merged-/usr: the package lists may name /lib/... for /usr/lib/... files.
    first = owners({real for _, real in wanted.values()})
    second = owners({re.sub(r"^/usr/lib/", "/lib/", real) for _, real in wanted.values()
                     if real not in first})
    pkgs = {}
    for so, (b, real) in wanted.items():
        owner = first.get(real) or second.get(re.sub(r"^/usr/lib/", "/lib/", real))
        if owner is None:
            problems.append(f"{b}: {so} ({real}) belongs to no Debian package")
        else:
            pkgs.setdefault(owner, set()).add(so)
    return pkgs


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    dockerfile, install_deps, binaries = sys.argv[1], sys.argv[2], sys.argv[3:]
    problems = []
    st = stages(dockerfile)
    if len(st) != 2:
        problems.append(f"expected 2 stages (build, runtime), found {len(st)}")
        print("\n".join(problems))
        return 1
    (build_from, build), (run_from, runtime) = st
    if not re.match(r"FROM debian:12 AS build$", build_from, re.I):
        problems.append(f"first stage must be 'FROM debian:12 AS build', is '{build_from}'")
    if not re.match(r"FROM debian:12-slim AS runtime$", run_from, re.I):
        problems.append(f"second stage must be 'FROM debian:12-slim AS runtime', is '{run_from}'")

    build_pkgs, run_pkgs = apt_packages(build), apt_packages(runtime)
    known = install_deps_packages(install_deps)
    for p in build_pkgs:
        if p not in known:
            problems.append(f"build stage installs {p}, which deploy/install-deps.sh does not list")
    deps = dpkg_status()
    reachable = closure(build_pkgs, deps)
    for p in run_pkgs:
        if p.endswith("-dev"):
            problems.append(f"runtime stage installs the development package {p}")
        elif p not in reachable:
            problems.append(f"runtime package {p} is no dependency of the build stage's packages")
    for owner, sonames in sorted(needed_packages(binaries, problems).items()):
        if owner not in run_pkgs and owner not in BASE_ESSENTIAL:
            problems.append(f"runtime stage lacks {owner} (provides {', '.join(sorted(sonames))})")

    users = [i.split(None, 1)[1] for i in runtime if i.upper().startswith("USER ")]
    if not users or users[-1].split(":")[0] in ("0", "root"):
        problems.append("runtime stage must end with a non-root USER")
    if not any(i.upper().startswith("VOLUME ") and "/var/lib/graindemd" in i for i in runtime):
        problems.append("runtime stage must declare VOLUME /var/lib/graindemd")
    if not any(i.upper().startswith("HEALTHCHECK ") and "graindem-health" in i for i in runtime):
        problems.append("runtime stage needs a HEALTHCHECK running graindem-health")
    if not any(i.upper().startswith("ENTRYPOINT ") and "graindemd" in i and "--config" in i
               for i in runtime):
        problems.append("ENTRYPOINT must run graindemd --config ...")
    if not any(i.upper().startswith("COPY --FROM=BUILD") for i in runtime):
        problems.append("runtime stage must COPY --from=build")

    for p in problems:
        print("Dockerfile:", p)
    if not problems:
        print(f"Dockerfile: OK ({len(build_pkgs)} build packages, {len(run_pkgs)} runtime "
              f"packages, {len(binaries)} binaries checked)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
