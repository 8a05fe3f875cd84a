#!/usr/bin/env python3
"""The ABI checks of the shared library (docs/abi.md "ABI check").

    check_abi.py exports LIB HEADER
        the library exports exactly the SH_API functions the header declares (no internal
        C++ symbol leaks out, none is missing)
    check_abi.py baseline LIB HEADER_DIR BASELINE
        abidiff finds no difference between the library and the committed baseline of this
        version (regenerate with tools/abi-baseline.sh, only together with a version bump)
    check_abi.py detects LIB HEADER_DIR BASELINE
        the check itself: abidiff reports the library built from the "future" header (every
        growable struct grown) as an ABI change against the same baseline
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile


def fail(msg):
    print("FAIL " + msg)
    sys.exit(1)


def header_functions(header):
    with open(header, encoding="utf-8") as f:
        text = f.read()
    return set(re.findall(r"SH_API\s+[^;(]*?SH_CALL\s+(sh_\w+)\s*\(", text))


def exported(lib):
    out = subprocess.run(["nm", "-D", "--defined-only", lib], check=True, capture_output=True,
                         text=True).stdout
    return set(line.split()[-1] for line in out.splitlines() if line.strip())


def abi_dump(lib, header_dir, out):
    """The library's ABI as tools/abi-baseline.sh writes it (the same abidw options)."""
    tool = shutil.which("abidw")
    if not tool:
        fail("abidw not found: install abigail-tools (tools/install-deps.sh does)")
    r = subprocess.run([tool, "--no-corpus-path", "--no-show-locs", "--no-comp-dir-path",
                        "--exported-interfaces-only", "--headers-dir", header_dir,
                        "--drop-private-types", lib], capture_output=True, text=True)
    if r.returncode != 0:
        fail("abidw failed: " + r.stderr.strip())
    with open(out, "w", encoding="utf-8") as f:
        f.write(r.stdout)


def abidiff(baseline, lib, header_dir):
    tool = shutil.which("abidiff")
    if not tool:
        fail("abidiff not found: install abigail-tools (tools/install-deps.sh does)")
    dump = os.path.join(tempfile.mkdtemp(prefix="sh_abi_"), "current.abi")
    abi_dump(lib, header_dir, dump)
    # --harmless: an appended field is a change too (abidiff filters it out by default).
    r = subprocess.run([tool, "--harmless", baseline, dump], capture_output=True, text=True)
    shutil.rmtree(os.path.dirname(dump), ignore_errors=True)
    return r.returncode, r.stdout + r.stderr


def main():
    mode = sys.argv[1]
    if mode == "exports":
        lib, header = sys.argv[2], sys.argv[3]
        declared, symbols = header_functions(header), exported(lib)
        if len(declared) < 40:
            fail("found only %d SH_API functions in %s" % (len(declared), header))
        extra, missing = sorted(symbols - declared), sorted(declared - symbols)
        print("header declares %d functions; the library exports %d symbols" %
              (len(declared), len(symbols)))
        if extra:
            fail("exported but not in the header (%d): %s" % (len(extra), ", ".join(extra[:10])))
        if missing:
            fail("declared but not exported: " + ", ".join(missing))
        print("ok: exactly the C API")
    elif mode in ("baseline", "detects"):
        lib, header_dir, baseline = sys.argv[2], sys.argv[3], sys.argv[4]
        if not os.path.exists(baseline):
            fail("no ABI baseline %s for this version: run tools/abi-baseline.sh" % baseline)
        rc, report = abidiff(baseline, lib, header_dir)
        print(report.strip())
        if mode == "baseline":
            if rc != 0:
                fail("the ABI differs from %s (abidiff exit %d). If intended: bump the version "
                     "and run tools/abi-baseline.sh (docs/abi.md)" % (os.path.basename(baseline), rc))
            print("ok: the ABI is the baseline's")
        else:
            if rc & 4 == 0:  # ABIDIFF_ABI_CHANGE
                fail("abidiff did not report the grown structs as an ABI change (exit %d)" % rc)
            print("ok: a grown struct is reported (exit %d)" % rc)
    else:
        fail("unknown mode " + mode)


if __name__ == "__main__":
    main()
