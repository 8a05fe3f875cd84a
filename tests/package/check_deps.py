#!/usr/bin/env python3
"""Checks that shipped binaries depend only on what every target system has (issue 17, part 2).

  check_deps.py [--expect-failure] [--readme README.md] BINARY...

ELF (readelf -d): every NEEDED entry is one of glibc's libc.so.6, libm.so.6, libpthread.so.0,
libdl.so.2, ld-linux-x86-64.so.2 or one of our own libraries (libsteadyhand.so.0), and never
libserialport (it is loaded with dlopen). PE (objdump -p): every "DLL Name" is a Windows system
DLL or our steadyhand.dll. Prints, from objdump -T, the highest GLIBC_ symbol version each ELF
binary needs and the highest of all: the minimum glibc of the release. With --readme, that
figure must be the one README.md states ("glibc X.Y or newer"). --expect-failure inverts the
verdict (the self-check: a binary that needs libstdc++ must be caught)."""
import re
import subprocess
import sys

LINUX_SYSTEM = {"libc.so.6", "libm.so.6", "libpthread.so.0", "libdl.so.2", "ld-linux-x86-64.so.2"}
OURS = {"libsteadyhand.so.0", "steadyhand.dll"}
WINDOWS_SYSTEM = re.compile(
    r"^(kernel32|user32|advapi32|ws2_32|msvcrt|ucrtbase|shell32|ole32|setupapi|bcrypt|ntdll|"
    r"api-ms-win-[a-z0-9-]+)\.dll$", re.I)


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit("%s failed: %s" % (" ".join(cmd), p.stderr.strip()))
    return p.stdout


def glibc_version(path):
    found = set(re.findall(r"GLIBC_([0-9]+(?:\.[0-9]+)*)", run(["objdump", "-T", path])))
    return max((tuple(int(x) for x in v.split(".")) for v in found), default=None)


def check(path):
    problems = []
    with open(path, "rb") as f:
        magic = f.read(4)
    if magic == b"\x7fELF":
        needed = re.findall(r"\(NEEDED\)\s+Shared library: \[([^\]]+)\]", run(["readelf", "-d", path]))
        for n in needed:
            if n.startswith("libserialport"):
                problems.append("needs %s (it must be loaded with dlopen)" % n)
            elif n not in LINUX_SYSTEM and n not in OURS:
                problems.append("needs %s, which not every system has" % n)
        v = glibc_version(path)
        print("%s: NEEDED %s; highest GLIBC_ %s" % (path, ", ".join(needed) or "-",
                                                   ".".join(map(str, v)) if v else "-"))
        return problems, v
    if magic[:2] == b"MZ":
        dlls = re.findall(r"DLL Name: (\S+)", run(["objdump", "-p", path]))
        for d in dlls:
            if not WINDOWS_SYSTEM.match(d) and d.lower() not in OURS:
                problems.append("imports %s, which is not a Windows system DLL" % d)
        print("%s: DLLs %s" % (path, ", ".join(dlls) or "-"))
        return problems, None
    return ["neither ELF nor PE"], None


def main(argv):
    expect_failure = "--expect-failure" in argv
    readme = None
    if "--readme" in argv:
        readme = argv[argv.index("--readme") + 1]
    files = [a for i, a in enumerate(argv) if not a.startswith("--") and
             (i == 0 or argv[i - 1] != "--readme")]
    bad = 0
    highest = None
    for f in files:
        problems, v = check(f)
        if v and (highest is None or v > highest):
            highest = v
        for p in problems:
            print("%s %s: %s" % ("caught:" if expect_failure else "FAIL:", f, p))
        bad += 1 if problems else 0
    if highest:
        figure = ".".join(map(str, highest))
        print("minimum glibc: %s (the highest GLIBC_ symbol version of these binaries)" % figure)
        if readme:
            text = open(readme, encoding="utf-8").read()
            m = re.search(r"glibc ([0-9.]+) or newer", text)
            if not m or m.group(1) != figure:
                print("FAIL: %s says %r; the binaries need glibc %s" %
                      (readme, m.group(0) if m else "no 'glibc X.Y or newer'", figure))
                return 1
            print("README states glibc %s or newer, as measured" % figure)
    if expect_failure:
        print("self-check: %d of %d binaries caught" % (bad, len(files)))
        return 0 if bad == len(files) else 1
    print("%d binaries checked, %d with dependencies outside the list" % (len(files), bad))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
