#!/usr/bin/env python3
"""The layering of native/src, checked (docs/architecture.md "Layers"): every #include "x/..."
of a source file must name its own layer or one the picture lets it use. A driver may use only
itself among the drivers (the scheme table, drivers/driver_registry.*, uses them all).

    check_layers.py check SRC_DIR      exit 1 and one line per forbidden include
    check_layers.py self-test SRC_DIR  a copy passes; the copy with a forbidden include fails
    check_layers.py links FILE         the layer libraries' link edges (native/CMakeLists.txt
                                       writes FILE: "steadyhand_<layer>: libraries...")
    check_layers.py links-self-test FILE
    check_layers.py roots DIR CXX -I...        the layers' private include roots (DIR: the build's
                                       layer_include): each holds its layer and the layers below
                                       it, nothing else; and through them the compiler finds a
                                       header of a lower layer and does not find one above
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

# layer: the layers it may include (besides itself and the public header, steadyhand/).
ALLOWED = {
    "base": set(),
    "filter": {"base"},
    "skeleton": {"base"},
    "record": {"base", "filter"},
    "drivers": {"base", "record"},
    "core": {"base", "filter", "skeleton", "drivers"},
    "output": {"base", "filter", "skeleton"},
    "tasks": {"base"},
    "api": {"base", "filter", "skeleton", "record", "drivers", "core", "output", "tasks"},
}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
SOURCES = (".h", ".hpp", ".c", ".cpp")


def unit_of(rel):
    """(layer, driver or None) of a path relative to SRC_DIR, e.g. drivers/yost/codec.cpp."""
    parts = rel.split("/")
    driver = parts[1] if parts[0] == "drivers" and len(parts) > 2 else None
    return parts[0], driver


def violations(src):
    out = []
    for root, _, files in os.walk(src):
        for name in sorted(files):
            if not name.endswith(SOURCES):
                continue
            path = os.path.join(root, name)
            rel = os.path.relpath(path, src).replace(os.sep, "/")
            layer, driver = unit_of(rel)
            if layer not in ALLOWED:
                out.append(f"{rel}: in no layer (add its folder to check_layers.py)")
                continue
            text = open(path, encoding="utf-8").read()
            for m in INCLUDE.finditer(text):
                inc = m.group(1)
                line = text.count("\n", 0, m.start()) + 1
                if "/" not in inc or inc.startswith("steadyhand/"):
                    continue  # the same folder, or the public header
                to_layer, to_driver = unit_of(inc)
                if to_layer == layer:
                    registry = rel.startswith("drivers/driver_registry.")
                    if layer == "drivers" and to_driver and driver != to_driver and not registry:
                        out.append(f"{rel}:{line}: includes {inc}: a driver may not use another")
                    continue
                if to_layer not in ALLOWED[layer]:
                    out.append(f"{rel}:{line}: includes {inc}: layer {layer} may not use "
                               f"{to_layer} (it may use: {', '.join(sorted(ALLOWED[layer])) or 'none'})")
    return out


# The internal libraries that are part of a layer without being its target.
PART_OF = {"steadyhand_yost_codec": "drivers", "steadyhand_natnet_proto": "drivers"}


def link_violations(text):
    out, seen = [], set()
    for line in text.splitlines():
        if ":" not in line:
            continue
        target, libs = line.split(":", 1)
        layer = target.strip().removeprefix("steadyhand_")
        if layer not in ALLOWED:
            out.append(f"{target}: not a layer library")
            continue
        seen.add(layer)
        for lib in libs.split():
            if lib.startswith("::@") or not lib.startswith("steadyhand_"):
                continue  # CMake's directory markers; outside libraries
            to = PART_OF.get(lib, lib.removeprefix("steadyhand_"))
            if to not in ALLOWED:
                out.append(f"{target} links {lib}: in no layer")
            elif to != layer and to not in ALLOWED[layer]:
                out.append(f"{target} links {lib}: layer {layer} may not use {to}")
    for layer in sorted(set(ALLOWED) - seen - {"api"}):  # api: the shims' object library
        out.append(f"no library for layer {layer}")
    return out


def below(layer):
    """The layers a layer's headers may reach, transitively, itself included."""
    out, todo = {layer}, [layer]
    while todo:
        for used in ALLOWED[todo.pop()]:
            if used not in out:
                out.add(used)
                todo.append(used)
    return out


def check_roots(root, cxx, flags):
    bad = []
    for layer in sorted(set(ALLOWED) - {"api"}):
        path = os.path.join(root, layer)
        if not os.path.isdir(path):
            bad.append(f"{layer}: no include root {path}")
            continue
        have = set(os.listdir(path))
        for extra in sorted(have - below(layer)):
            bad.append(f"{layer}: its include root holds {extra}, a layer it may not use")
        for missing in sorted(below(layer) - have):
            bad.append(f"{layer}: its include root lacks {missing}")
    # Through the filter's root: a base header compiles, a core header is not even found.
    with tempfile.TemporaryDirectory() as tmp:
        for header, should_compile in (("base/error.hpp", True), ("core/events.hpp", False)):
            tu = os.path.join(tmp, "probe.cpp")
            with open(tu, "w", encoding="utf-8") as f:
                f.write(f'#include "{header}"\n')
            cmd = [cxx, "-std=c++17", "-fsyntax-only", "-I" + os.path.join(root, "filter")] + flags + [tu]
            r = subprocess.run(cmd, capture_output=True, text=True)
            if should_compile and r.returncode != 0:
                bad.append(f"filter: {header} does not compile through its root:\n{r.stderr}")
            if not should_compile and (r.returncode == 0 or "No such file" not in r.stderr):
                bad.append(f"filter: {header} was found through its root (rc {r.returncode})")
            else:
                print(f"roots: filter including {header}: "
                      f"{'compiles' if should_compile else 'not found, as it must be'}")
    return bad


def main():
    if len(sys.argv) >= 4 and sys.argv[1] == "roots":
        bad = check_roots(sys.argv[2], sys.argv[3], sys.argv[4:])
        for b in bad:
            print(b)
        print(f"roots: {len(bad)} problem(s)" if bad else "roots: every layer sees only what it may")
        return 1 if bad else 0
    if len(sys.argv) != 3 or sys.argv[1] not in ("check", "self-test", "links", "links-self-test"):
        print(__doc__, file=sys.stderr)
        return 2
    src = sys.argv[2]
    if sys.argv[1].startswith("links"):
        text = open(src, encoding="utf-8").read()
        bad = link_violations(text)
        if sys.argv[1] == "links":
            for b in bad:
                print(b)
            print(f"layer links: {len(bad)} forbidden edge(s)" if bad else "layer links: every edge allowed")
            return 1 if bad else 0
        if bad:
            print("links self-test: the file itself fails:\n" + "\n".join(bad))
            return 1
        wrong = text.replace("steadyhand_filter: ", "steadyhand_filter: steadyhand_core ", 1)
        got = link_violations(wrong)
        if wrong == text or not any("steadyhand_filter links steadyhand_core" in g for g in got):
            print("links self-test: an edge from filter to core was not reported")
            return 1
        print("links self-test: " + got[0])
        print("links self-test: passed")
        return 0
    if sys.argv[1] == "check":
        bad = violations(src)
        for b in bad:
            print(b)
        print(f"layers: {len(bad)} forbidden include(s)" if bad else "layers: every include allowed")
        return 1 if bad else 0
    # self-test: the check itself, on copies, through its command line.
    with tempfile.TemporaryDirectory() as tmp:
        copy = os.path.join(tmp, "src")
        shutil.copytree(src, copy)
        me = [sys.executable, os.path.abspath(__file__), "check", copy]
        clean = subprocess.run(me, capture_output=True, text=True)
        if clean.returncode != 0:
            print("self-test: the unmodified copy fails:\n" + clean.stdout)
            return 1
        cases = [("filter/paper_equations.cpp", '#include "core/tracker.hpp"', "layer filter may not use core"),
                 ("record/format.cpp", '#include "drivers/sim/sim_driver.hpp"', "layer record may not use drivers"),
                 ("core/tracker.cpp", '#include "record/recorder.hpp"', "layer core may not use record"),
                 ("drivers/yost/codec.cpp", '#include "drivers/natnet/natnet_parser.hpp"',
                  "a driver may not use another")]
        for rel, line, expect in cases:
            path = os.path.join(copy, rel)
            original = open(path, encoding="utf-8").read()
            with open(path, "w", encoding="utf-8") as f:
                f.write(line + "\n" + original)
            r = subprocess.run(me, capture_output=True, text=True)
            with open(path, "w", encoding="utf-8") as f:
                f.write(original)
            if r.returncode != 1 or f"{rel}:1:" not in r.stdout or expect not in r.stdout:
                print(f"self-test: {line} in {rel} was not reported as '{expect}':\n{r.stdout}")
                return 1
            print(f"self-test: {line} in {rel} reported: {r.stdout.splitlines()[0]}")
    print("self-test: passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
