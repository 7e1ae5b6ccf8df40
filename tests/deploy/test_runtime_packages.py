#!/usr/bin/env python3
"""deploy/runtime-packages.txt covers what the binary links, and installs nothing the build
machine does not have.

    test_runtime_packages.py PEMRENDER_BINARY

1. Every library `ldd` resolves belongs (dpkg -S) to a listed package or to a dependency of
   one (apt-cache depends --recurse over installed packages: what apt would pull in too).
2. Every listed package is in scripts/install-deps.sh's list or a dependency of one of
   those, so the runtime image never needs a package the build was not made against.
"""
import os
import re
import subprocess
import sys

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def listed(path):
    with open(path) as f:
        return [line.split("#")[0].strip() for line in f if line.split("#")[0].strip()]


def install_deps_packages():
    # The `packages=( ... )` array of scripts/install-deps.sh.
    with open(os.path.join(REPO, "scripts", "install-deps.sh")) as f:
        text = f.read()
    body = re.search(r"^packages=\((.*?)^\)", text, re.S | re.M).group(1)
    return [w for line in body.splitlines() for w in line.split("#")[0].split()]


def closure(packages):
    """The packages and everything they depend on (Depends and PreDepends), installed ones only."""
    out = subprocess.run(["apt-cache", "depends", "--recurse", "--installed", "--no-recommends", "--no-suggests",
                          "--no-conflicts", "--no-breaks", "--no-replaces", "--no-enhances", *packages],
                         capture_output=True, text=True, check=True).stdout
    names = set(packages)
    for line in out.splitlines():
        m = re.match(r"^\s*\|?(?:Pre)?Depends:\s*<?([^\s>:]+)", line)
        if m:
            names.add(m.group(1))
        elif line and not line[0].isspace():
            names.add(line.strip().strip("<>").split(":")[0])
    return names


def owners(paths):
    """{library: package}, from one dpkg -S over every spelling of every path: with merged /usr,
    ldd may say /lib/... where dpkg recorded /usr/lib/... or the other way."""
    spellings = {}
    for path in paths:
        for p in {path, os.path.realpath(path)}:
            for q in (p, p[4:] if p.startswith("/usr/") else "/usr" + p):
                spellings.setdefault(q, path)
    out = subprocess.run(["dpkg", "-S", *spellings], capture_output=True, text=True).stdout
    found = {}
    for line in out.splitlines():
        pkgs, _, file = line.partition(": ")
        if file in spellings:
            found[spellings[file]] = pkgs.split(",")[0].split(":")[0].strip()
    unowned = sorted(set(paths) - set(found))
    assert not unowned, "no Debian package owns " + ", ".join(unowned)
    return found


def uncovered(owned, packages):
    covered = closure(packages)
    return sorted({f"{pkg} ({lib})" for lib, pkg in owned.items() if pkg not in covered})


def main():
    binary = sys.argv[1]
    runtime = listed(os.path.join(REPO, "deploy", "runtime-packages.txt"))
    assert runtime, "deploy/runtime-packages.txt lists nothing"
    ldd = subprocess.run(["ldd", binary], capture_output=True, text=True, check=True).stdout
    assert "not found" not in ldd, ldd
    libraries = re.findall(r"=>\s*(/\S+)", ldd) + re.findall(r"^\s*(/\S+ld-linux\S*)", ldd, re.M)
    assert len(libraries) > 5, ldd
    owned = owners(libraries)
    missing = uncovered(owned, runtime)
    assert not missing, "linked but not in deploy/runtime-packages.txt or their dependencies: " + ", ".join(missing)
    # The check can fail: without OpenImageIO's package its libraries are uncovered.
    assert uncovered(owned, [p for p in runtime if p != "libopenimageio2.4"]), "the coverage check cannot fail"

    build = closure(install_deps_packages())
    extra = [p for p in runtime if p not in build]
    assert not extra, "in deploy/runtime-packages.txt but not installed by scripts/install-deps.sh: " + ", ".join(extra)
    print(f"{len(libraries)} linked libraries from {len(set(owned.values()))} packages, covered by the "
          f"{len(runtime)} listed runtime packages; all of them within install-deps.sh's closure")


if __name__ == "__main__":
    main()
