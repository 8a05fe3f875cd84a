#!/usr/bin/env python3
"""One default everywhere: no caller outside the tests chooses a filter mode by itself.

  check_default_mode.py --root REPO
  check_default_mode.py --self-test --root REPO

The library's default mode (sh_tracker_desc_init, sh_filter_params_init) is the one the
bindings, the demo and the CLI use unless the user asks for another. This scans them (ROOTS
below) for a mode written into the code:

- C/C++: a SH_FILTER_MODE_OFF / _PAPER / _IMPROVED token (IMPROVED too: hard-coding today's
  default would silently part from the library's when it changes);
- C#: CorrectionMode.Off / .Paper / .Improved, or a number cast to CorrectionMode;
- C#, GDScript, Godot and Unity scenes: a filter/correction mode set to a number; a Unity
  scene's correctionMode must be CorrectionMode.Default (its value read from Types.cs);
- a quoted mode name ("paper", "improved"; "off" on a line about a mode) used as a value;
- text stating a default mode other than the library's ("default paper", "paper (default)");
- scripts: `--mode paper` / `--mode off` passed to a program.

Not a choice, so never reported: reading a mode (`== SH_FILTER_MODE_PAPER`, `case ...:`), a
line naming all three modes or all three names (enumerating every mode), a line mapping a user-typed name to its
mode (`"paper"` and SH_FILTER_MODE_PAPER together: the parsing of `--mode paper`), comparing a
user's string with a name, and enum definitions (they use neither form). The few deliberate
choices left are in ALLOWED, each with its reason.

Prints `path:line: what: text` for every hit and exits 1 if there is any.
--self-test plants violations in a temporary copy and expects each to be caught at its line
(and the unchanged copy to pass): the check must be able to fail.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile

# Everything outside the tests that creates a tracker or tells a user about modes.
ROOTS = [
    "unity_plugin/Runtime",
    "unity_plugin/Editor",
    "unity_plugin/Samples~",
    "unity_plugin/Documentation~",
    "unity_plugin/README.md",
    "godot_plugin",
    "demo",
    "native/tools",
    "native/experiments",
    "tools",
]
TYPES_CS = "unity_plugin/Runtime/Interop/Types.cs"

# (path, regex on the line or None for the whole file, why that choice is deliberate)
ALLOWED = [
    ("demo/src/experiments.cpp", r"StaticTest>\(tracker_, opt_\.mode, nullptr, SH_FILTER_MODE_OFF,",
     "the live static test's companion series, in OFF beside the corrected one: showing OFF is "
     "the demo's point"),
    ("native/experiments/src/static_test.cpp", None,
     "the paper's static test runs OFF, PAPER and IMPROVED side by side on the same samples"),
    ("native/experiments/include/steadyhand_experiments/static_test.hpp", None,
     "the static test's per-mode series (see static_test.cpp)"),
]

CPP = (".c", ".h", ".cpp", ".hpp", ".in")
ENGINE = (".cs", ".gd", ".tscn", ".tres")
UNITY_YAML = (".unity", ".prefab", ".asset")
SCRIPTS = (".sh", ".py", ".cmake", ".txt")
TEXT = CPP + ENGINE + UNITY_YAML + SCRIPTS + (".md", ".xml", ".cfg", ".json")

MODES = ("OFF", "PAPER", "IMPROVED")
C_TOKEN = re.compile(r"\bSH_FILTER_MODE_(OFF|PAPER|IMPROVED)\b")
C_READ = re.compile(r"(?:[=!]=\s*|\bcase\s+)SH_FILTER_MODE_(OFF|PAPER|IMPROVED)\b")
CS_TOKEN = re.compile(r"\bCorrectionMode\s*\.\s*(Off|Paper|Improved)\b")
CS_CAST = re.compile(r"\(\s*(?:Steadyhand\.(?:Interop\.)?)?CorrectionMode\s*\)\s*\(?\s*-?\d")
NUMERIC = re.compile(r"\b(?:filter_?mode|correction_?mode)\b(?:\s*:\s*[A-Za-z_]\w*)?"
                     r"\s*(?::=|=(?!=)|:)\s*\(?\s*-?\d", re.I)
YAML_MODE = re.compile(r"^\s*correctionMode:\s*(-?\d+)\s*$")
QUOTED = re.compile(r"([\"'])(paper|improved|off)\1", re.I)
COMPARED = r"(?:[=!]=\s*{q}|{q}\s*[=!]=|strcmp\s*\([^)]*{q}|\bcase\s+{q})"
DEFAULT_TEXT = re.compile(r"\bdefault\b\W{0,3}(paper|off)\b|\b(paper|off)\W{0,3}\(?default\b",
                          re.I)
ABOUT_MODE = re.compile(r"mode|correction", re.I)
SCRIPT_MODE = re.compile(r"--mode(?:=|\s+)['\"]?(paper|off)\b", re.I)


def default_value(root):
    """The value of CorrectionMode.Default in the binding, or None."""
    try:
        text = open(os.path.join(root, TYPES_CS), encoding="utf-8").read()
    except OSError:
        return None
    enum = re.search(r"enum\s+CorrectionMode\b[^{]*\{(.*?)\}", text, re.S)
    if not enum:
        return None
    m = re.search(r"\bDefault\s*=\s*(-?\d+)", enum.group(1))
    return int(m.group(1)) if m else None


def files(root):
    for top in ROOTS:
        path = os.path.join(root, top)
        if os.path.isfile(path):
            yield top
            continue
        for dirpath, dirnames, filenames in os.walk(path):
            dirnames[:] = sorted(d for d in dirnames if not d.startswith("."))
            for f in sorted(filenames):
                if f.endswith(".meta") or not (f.endswith(TEXT) or f == "CMakeLists.txt"):
                    continue
                yield os.path.relpath(os.path.join(dirpath, f), root).replace(os.sep, "/")


def allowed(rel, line):
    for path, pattern, _ in ALLOWED:
        if rel == path and (pattern is None or re.search(pattern, line)):
            return True
    return False


def line_problems(rel, line, default):
    """What in this line chooses a mode (a list of short descriptions)."""
    out = []
    ext = os.path.splitext(rel)[1]
    if ext in CPP or ext in ENGINE:
        every_mode = all(re.search(r"\bSH_FILTER_MODE_%s\b" % m, line) for m in MODES)
        reads = {m.start(1) for m in C_READ.finditer(line)}
        for m in C_TOKEN.finditer(line):
            name = m.group(1).lower()
            if every_mode or m.start(1) in reads or re.search(r"[\"']%s[\"']" % name, line):
                continue
            out.append("hard-coded SH_FILTER_MODE_" + m.group(1))
    if ext in ENGINE:
        for m in CS_TOKEN.finditer(line):
            out.append("hard-coded CorrectionMode." + m.group(1))
        if CS_CAST.search(line):
            out.append("a number cast to CorrectionMode")
        if NUMERIC.search(line):
            out.append("a mode set to a number")
    if ext in UNITY_YAML:
        m = YAML_MODE.match(line)
        if m and (default is None or int(m.group(1)) != default):
            out.append("serialized correctionMode %s, not CorrectionMode.Default (%s)" %
                       (m.group(1), default))
    every_name = len({m.group(2).lower() for m in QUOTED.finditer(line)}) == len(MODES)
    if (ext in CPP or ext in ENGINE) and not every_name:
        for m in QUOTED.finditer(line):
            name = m.group(2)
            if name.lower() == "off" and not ABOUT_MODE.search(line):
                continue  # "off" of something else (a view, a switch)
            q = re.escape(m.group(0))
            if re.search(r"\bSH_FILTER_MODE_%s\b" % name.upper(), line) or \
               re.search(COMPARED.format(q=q), line):
                continue  # the user's name for a mode, parsed
            out.append("the mode name %s used as a value" % m.group(0))
    if ABOUT_MODE.search(line) and DEFAULT_TEXT.search(line):
        out.append("states a default mode other than the library's")
    if ext in SCRIPTS and SCRIPT_MODE.search(line):
        out.append("passes a mode other than the library's default")
    return out


def check(root):
    problems = []
    default = default_value(root)
    if default is None:
        problems.append("%s: no CorrectionMode.Default (the binding's 'library default' value)" %
                        TYPES_CS)
    for rel in files(root):
        try:
            lines = open(os.path.join(root, rel), encoding="utf-8").read().splitlines()
        except (OSError, UnicodeDecodeError):
            continue
        for n, line in enumerate(lines, 1):
            if allowed(rel, line):
                continue
            for what in line_problems(rel, line, default):
                problems.append("%s:%d: %s: %s" % (rel, n, what, line.strip()))
    return problems


# Self-test -------------------------------------------------------------------------------

# (file, text to find, replacement, what the check must then report at that line)
PLANTS = [
    ("demo/src/options.hpp", "sh_filter_mode mode = library_default_mode();",
     "sh_filter_mode mode = SH_FILTER_MODE_PAPER;", "hard-coded SH_FILTER_MODE_PAPER"),
    ("demo/src/options.hpp", "sh_filter_mode mode = library_default_mode();",
     "sh_filter_mode mode = SH_FILTER_MODE_IMPROVED;", "hard-coded SH_FILTER_MODE_IMPROVED"),
    ("demo/src/options.hpp", "sh_filter_mode mode = library_default_mode();",
     "sh_filter_mode mode = SH_FILTER_MODE_OFF;", "hard-coded SH_FILTER_MODE_OFF"),
    ("demo/src/options.cpp", "the tracker's own mode (events, cube task; default: the ",
     "the tracker's own mode (events, cube task; default paper) ", "states a default mode"),
    ("demo/src/main.cpp", "tracking.open(opt.uris, opt.mode,",
     "tracking.open(opt.uris, SH_FILTER_MODE_PAPER,", "hard-coded SH_FILTER_MODE_PAPER"),
    ("native/tools/cmd_stream.cpp", 'a.get("mode", "")', 'a.get("mode", "paper")',
     'the mode name "paper" used as a value'),
    ("native/tools/record/cmd_record.cpp", "filter mode recorded with the session: improved",
     "filter mode recorded with the session: paper (default), improved",
     "states a default mode"),
    ("native/tools/cli_args.cpp", "if (name.empty()) return true;",
     "if (name.empty()) { out = SH_FILTER_MODE_OFF; return true; }",
     "hard-coded SH_FILTER_MODE_OFF"),
    ("native/experiments/src/cube_task.cpp", None, "sh_filter_mode m = SH_FILTER_MODE_PAPER;",
     "hard-coded SH_FILTER_MODE_PAPER"),
    ("godot_plugin/src/steadyhand_tracker.cpp", "sh_tracker_desc_init(&desc);",
     "sh_tracker_desc_init(&desc); desc.filter_mode = SH_FILTER_MODE_PAPER;",
     "hard-coded SH_FILTER_MODE_PAPER"),
    ("godot_plugin/addons/steadyhand/segment_follower.gd", None,
     "@export var correction_mode: int = 1", "a mode set to a number"),
    ("unity_plugin/Runtime/Core/Tracker.cs",
     "public CorrectionMode CorrectionMode = CorrectionMode.Default;",
     "public CorrectionMode CorrectionMode = CorrectionMode.Paper;",
     "hard-coded CorrectionMode.Paper"),
    ("unity_plugin/Runtime/Core/Tracker.cs", "desc.FilterMode = options.CorrectionMode;",
     "desc.FilterMode = (CorrectionMode)1;", "a number cast to CorrectionMode"),
    ("unity_plugin/Runtime/Components/SteadyhandTracker.cs",
     "correctionMode = CorrectionMode.Default;", "correctionMode = CorrectionMode.Improved;",
     "hard-coded CorrectionMode.Improved"),
    ("unity_plugin/Samples~/CubeTask/CubeTask.unity", "correctionMode: -1", "correctionMode: 1",
     "serialized correctionMode 1"),
    ("tools/demo.sh", None, 'exec "$demo" --mode paper "$@"',
     "passes a mode other than the library's default"),
]


def run(root):
    r = subprocess.run([sys.executable, os.path.abspath(__file__), "--root", root],
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
    return r.returncode, r.stdout


def self_test(root):
    failures = []
    with tempfile.TemporaryDirectory(prefix="sh-default-mode-") as tmp:
        for top in ROOTS:
            src, dst = os.path.join(root, top), os.path.join(tmp, top)
            os.makedirs(os.path.dirname(dst), exist_ok=True)
            if os.path.isdir(src):
                shutil.copytree(src, dst, ignore=shutil.ignore_patterns(".*", "bin"))
            elif os.path.isfile(src):
                shutil.copy2(src, dst)
        rc, out = run(tmp)
        if rc != 0:
            failures.append("the unchanged copy fails:\n" + out)
        for rel, find, replace, expect in PLANTS:
            path = os.path.join(tmp, rel)
            original = open(path, encoding="utf-8").read() if os.path.exists(path) else None
            if find is None:  # a new last line
                text = (original or "").rstrip("\n") + "\n" + replace + "\n"
                line = text.count("\n")
            else:
                if original is None or find not in original:
                    failures.append("%s: cannot plant (no %r)" % (rel, find))
                    continue
                at = original.index(find)
                text = original[:at] + replace + original[at + len(find):]
                line = original.count("\n", 0, at) + 1
            with open(path, "w", encoding="utf-8") as f:
                f.write(text)
            rc, out = run(tmp)
            where = "%s:%d: " % (rel, line)
            hit = any(l.startswith(where) and expect in l for l in out.splitlines())
            if rc != 1 or not hit:
                failures.append("planted in %s (%s): expected exit 1 and '%s... %s', got %d:\n%s" %
                                (rel, replace, where, expect, rc, out))
            else:
                print("caught: " + next(l for l in out.splitlines() if l.startswith(where)))
            if original is None:
                os.remove(path)
            else:
                with open(path, "w", encoding="utf-8") as f:
                    f.write(original)
        # No Default in the binding's enum: caught too (the scene rule has nothing to compare to).
        types = os.path.join(tmp, TYPES_CS)
        text = open(types, encoding="utf-8").read()
        with open(types, "w", encoding="utf-8") as f:
            f.write(re.sub(r"\bDefault\s*=\s*-?\d+\s*,", "", text))
        rc, out = run(tmp)
        if rc != 1 or "no CorrectionMode.Default" not in out:
            failures.append("a binding without CorrectionMode.Default passes:\n" + out)
    for f in failures:
        print("SELF-TEST FAILED: " + f)
    print("self-test: %d plants, %d failures" % (len(PLANTS) + 1, len(failures)))
    return 1 if failures else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--root", required=True, help="the repository root")
    ap.add_argument("--self-test", action="store_true")
    a = ap.parse_args()
    if a.self_test:
        return self_test(a.root)
    problems = check(a.root)
    for p in problems:
        print(p)
    if problems:
        print("%d place(s) choose a filter mode instead of the library's default "
              "(tests/bindings/check_default_mode.py)" % len(problems))
        return 1
    print("no filter mode chosen outside the allowed places (%d allowed)" % len(ALLOWED))
    return 0


if __name__ == "__main__":
    sys.exit(main())
