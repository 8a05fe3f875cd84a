#!/usr/bin/env python3
"""Checks the Unity package (standard library only).

  check_unity_package.py --package unity_plugin --version X.Y.Z [--tarball PKG.tgz]
  check_unity_package.py --self-test --package unity_plugin --version X.Y.Z

- package.json parses, has a valid UPM name, version == the CMake project version, a Unity
  minimum version, samples whose paths exist, and https documentationUrl, changelogUrl and
  licensesUrl (a URL into the repository's unity_plugin/ names a file the package has); the
  binding's C# version constant agrees;
- CHANGELOG.md: every version heading reads "## [x.y.z] - YYYY-MM-DD" (a real date), the first
  one is the package version;
- no build files (CMakeLists.txt, *.cmake) where Unity imports them: they live in Build~;
- every .asmdef parses, names are unique, references resolve, test assemblies carry the
  UNITY_INCLUDE_TESTS constraint and editor assemblies are Editor-only;
- every file and folder Unity imports (and every file of a sample) has a .meta with
  fileFormatVersion 2 and a well-formed GUID, GUIDs are unique, no .meta is orphaned (none at
  all: the native plugins and their metas exist only in the assembled tarball), no native binary
  in the package folder itself, scripts referenced from sample scenes exist;
- the plain C# layer (Runtime/Interop, Runtime/Core) never mentions UnityEngine/UnityEditor;
- every C# file that uses UnityEngine, UnityEditor or NUnit is listed in the README's section
  "What was never compiled here" (nothing here compiles them);
- FindObjectOfType/FindObjectsOfType (obsolete from Unity 2023.1) only in the #else branch of
  an #if UNITY_2023_1_OR_NEWER; no Shader.Find (a built-in pipeline shader is magenta in
  URP/HDRP, and a shader no scene references is stripped from players);
- with --tarball: the tarball holds package/ with the same checks plus the native binaries of
  Linux x64 (and of Windows x64 with --windows), each plugin .meta equal to its golden copy
  (--golden, unity_plugin/Build~/golden_metas), libsteadyhand.so an ELF file that does not need
  libserialport (it loads it with dlopen) with libserialport.so beside it.
--self-test breaks copies of the package in known ways and expects each to be caught.
Prints every problem and exits 1 if there is any.
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tarfile
import tempfile

GUID = re.compile(r"^guid: ([0-9a-f]{32})\s*$", re.M)
NAME = re.compile(r"^[a-z0-9][a-z0-9._-]*\.[a-z0-9._-]+$")
UNITY_ASSEMBLIES = {"UnityEngine.TestRunner", "UnityEditor.TestRunner"}
BINARIES = {"linux-x86_64": ("Runtime/Plugins/Linux/x86_64/libsteadyhand.so",
                             "Runtime/Plugins/Linux/x86_64/libserialport.so"),
            "windows-x86_64": ("Runtime/Plugins/Windows/x86_64/steadyhand.dll",)}
PLUGIN_PLATFORM = {".so": "Standalone: Linux64", ".dll": "Standalone: Win64"}
NATIVE_BINARY = re.compile(r"^Runtime/Plugins/.+(\.so|\.so\.[0-9.]+|\.dll|\.dylib|\.bundle|\.a)$")
URL_KEYS = ("documentationUrl", "changelogUrl", "licensesUrl")
CHANGELOG_VERSION = re.compile(r"^## \[(\d+\.\d+\.\d+)\] - (\d{4})-(\d{2})-(\d{2})$")
BUILD_FILE = re.compile(r"(^|/)(CMakeLists\.txt|[^/]+\.cmake)$")
NEVER_COMPILED = "## What was never compiled here"
UNITY_CODE = re.compile(r"\b(UnityEngine|UnityEditor|NUnit)\b")
OBSOLETE_FIND = re.compile(r"\bFindObjects?OfType\b")


def hidden(name):
    return name.startswith(".") or name.endswith("~")


def unity_assets(root):
    """Package-relative paths Unity imports (need a .meta), plus every entry of Samples~/*."""
    out = []
    for dirpath, dirnames, filenames in os.walk(root):
        rel = os.path.relpath(dirpath, root)
        parts = [] if rel == "." else rel.split(os.sep)
        in_sample = len(parts) >= 1 and parts[0] == "Samples~"
        if any(hidden(p) for p in parts) and not in_sample:
            dirnames[:] = []
            continue
        keep = []
        for d in sorted(dirnames):
            if hidden(d) and not (d == "Samples~" and not parts):
                continue
            keep.append(d)
            if not (d == "Samples~" and not parts):
                out.append(os.path.join(rel, d) if parts else d)
        dirnames[:] = keep
        for f in sorted(filenames):
            if f.endswith(".meta") or (hidden(f) and not in_sample):
                continue
            if f.startswith("."):
                continue
            out.append(os.path.join(rel, f) if parts else f)
    return [p.replace(os.sep, "/") for p in out]


def check_tree(root, version, errors, need_binaries, platforms=("linux-x86_64",)):
    def err(msg):
        errors.append(msg)

    # package.json -------------------------------------------------------------------------
    try:
        with open(os.path.join(root, "package.json"), encoding="utf-8") as f:
            pkg = json.load(f)
    except (OSError, ValueError) as e:
        err("package.json: does not parse: %s" % e)
        pkg = {}
    if pkg:
        if not NAME.match(pkg.get("name", "")):
            err("package.json: name %r is not a lowercase reverse-domain UPM name" % pkg.get("name"))
        if pkg.get("version") != version:
            err("package.json: version %r != project version %s" % (pkg.get("version"), version))
        if not re.match(r"^\d{4}\.\d+$", str(pkg.get("unity", ""))):
            err("package.json: 'unity' minimum version missing or malformed")
        for key in ("displayName", "description"):
            if not pkg.get(key):
                err("package.json: %s missing" % key)
        for s in pkg.get("samples", []):
            if not os.path.isdir(os.path.join(root, s.get("path", "?"))):
                err("package.json: sample path %r does not exist" % s.get("path"))
        for key in URL_KEYS:
            url = str(pkg.get(key, ""))
            if not re.match(r"^https://[^\s/]+/\S+$", url):
                err("package.json: %s missing or not an https URL" % key)
            elif "/unity_plugin/" in url:
                # A URL into the package's own folder in the repository names a file it has.
                rel = url.split("/unity_plugin/", 1)[1].split("#")[0]
                if not os.path.exists(os.path.join(root, rel)):
                    err("package.json: %s names %s, which the package does not have" % (key, rel))
    check_changelog(root, version, err)
    lib_cs = os.path.join(root, "Runtime/Core/Library.cs")
    if os.path.exists(lib_cs):
        m = re.search(r'BindingVersion = "([^"]+)"', open(lib_cs, encoding="utf-8").read())
        if not m or m.group(1) != version:
            err("Runtime/Core/Library.cs: BindingVersion %r != %s" % (m and m.group(1), version))
    else:
        err("Runtime/Core/Library.cs missing")

    # asmdef -------------------------------------------------------------------------------
    asmdefs = {}
    for dirpath, _, filenames in os.walk(root):
        for f in filenames:
            if f.endswith(".asmdef"):
                p = os.path.join(dirpath, f)
                rel = os.path.relpath(p, root).replace(os.sep, "/")
                try:
                    with open(p, encoding="utf-8") as fh:
                        d = json.load(fh)
                except ValueError as e:
                    err("%s: does not parse: %s" % (rel, e))
                    continue
                if not d.get("name"):
                    err("%s: no name" % rel)
                elif d["name"] in asmdefs:
                    err("%s: duplicate assembly name %s" % (rel, d["name"]))
                asmdefs[d.get("name")] = (rel, d)
    for name, (rel, d) in asmdefs.items():
        for r in d.get("references", []):
            if r not in asmdefs and r not in UNITY_ASSEMBLIES and not r.startswith("GUID:"):
                err("%s: reference %s resolves to nothing" % (rel, r))
        if rel.startswith("Tests/") and "UNITY_INCLUDE_TESTS" not in d.get("defineConstraints", []):
            err("%s: test assembly without the UNITY_INCLUDE_TESTS constraint" % rel)
        if rel.startswith("Tests/") and d.get("autoReferenced", True):
            err("%s: test assembly must not be autoReferenced" % rel)
        if (rel.startswith("Editor/") or rel.startswith("Tests/Editor/")) and d.get("includePlatforms") != ["Editor"]:
            err("%s: editor assembly must be Editor-only" % rel)
    for needed in ("Runtime/Steadyhand.Runtime.asmdef", "Editor/Steadyhand.Editor.asmdef",
                   "Tests/Runtime/Steadyhand.Tests.Runtime.asmdef",
                   "Tests/Editor/Steadyhand.Tests.Editor.asmdef"):
        if not os.path.exists(os.path.join(root, needed)):
            err("%s missing" % needed)
    for needed in ("README.md", "CHANGELOG.md", "LICENSE.md", "Third Party Notices.md",
                   "Documentation~/index.md", "Runtime/Interop/NativeMethods.cs"):
        if not os.path.exists(os.path.join(root, needed)):
            err("%s missing" % needed)

    # .meta --------------------------------------------------------------------------------
    guids = {}
    assets = unity_assets(root)
    for a in assets:
        meta = os.path.join(root, a + ".meta")
        if not os.path.exists(meta):
            err("%s: no .meta" % a)
            continue
        text = open(meta, encoding="utf-8").read()
        if not text.startswith("fileFormatVersion: 2\n"):
            err("%s.meta: not fileFormatVersion 2" % a)
        m = GUID.search(text)
        if not m:
            err("%s.meta: no well-formed guid" % a)
            continue
        g = m.group(1)
        if g in guids:
            err("%s.meta: guid %s also used by %s" % (a, g, guids[g]))
        guids[g] = a
        if NATIVE_BINARY.match(a):
            if not need_binaries:
                err("%s: a native binary in the package folder (binaries are never committed; "
                    "tools/package.sh puts them into the tarball)" % a)
            want = PLUGIN_PLATFORM.get(os.path.splitext(a)[1])
            block = text.split(want or "?", 1)[1] if want and want in text else ""
            if "PluginImporter" not in text or not re.match(r"\s*second:\s*enabled: 1", block):
                err("%s.meta: not a PluginImporter enabled for %s" % (a, want))
    for a in assets:
        if BUILD_FILE.search(a):
            err("%s: a build file where Unity imports it as an asset (put it under Build~/)" % a)
    asset_set = set(assets)
    for dirpath, dirnames, filenames in os.walk(root):
        # Unity never imports hidden folders (Build~ holds the golden plugin metas), Samples~ aside.
        dirnames[:] = [d for d in dirnames if not hidden(d) or d == "Samples~"]
        for f in filenames:
            if not f.endswith(".meta"):
                continue
            rel = os.path.relpath(os.path.join(dirpath, f), root).replace(os.sep, "/")[:-5]
            if rel not in asset_set:
                err("%s.meta: orphaned (no such file or folder)" % rel)
    if need_binaries:
        for platform in platforms:
            for b in BINARIES[platform]:
                if b not in asset_set:
                    err("%s: missing from the package" % b)
    # Scenes reference scripts by GUID.
    for a in assets:
        if a.endswith(".unity") or a.endswith(".prefab"):
            text = open(os.path.join(root, a), encoding="utf-8").read()
            for g in re.findall(r"m_Script: \{fileID: 11500000, guid: ([0-9a-f]{32})", text):
                if g not in guids or not guids[g].endswith(".cs"):
                    err("%s: references script guid %s that is not in the package" % (a, g))

    # The plain C# layer ---------------------------------------------------------------------
    for sub in ("Runtime/Interop", "Runtime/Core"):
        d = os.path.join(root, sub)
        for f in sorted(os.listdir(d)) if os.path.isdir(d) else []:
            if f.endswith(".cs"):
                for n, line in enumerate(open(os.path.join(d, f), encoding="utf-8"), 1):
                    code = line.split("//")[0]
                    if "UnityEngine" in code or "UnityEditor" in code:
                        err("%s/%s:%d: the plain C# layer must not use UnityEngine" % (sub, f, n))
    check_unity_code(root, assets, err)
    return pkg


def check_changelog(root, version, err):
    try:
        lines = open(os.path.join(root, "CHANGELOG.md"), encoding="utf-8").read().splitlines()
    except OSError:
        return  # reported as missing below
    versions = []
    for n, line in enumerate(lines, 1):
        if not line.startswith("## "):
            continue
        m = CHANGELOG_VERSION.match(line)
        if not m:
            err("CHANGELOG.md:%d: %r is not '## [x.y.z] - YYYY-MM-DD'" % (n, line))
            continue
        y, mo, d = (int(g) for g in m.groups()[1:])
        if not (1 <= mo <= 12 and 1 <= d <= 31 and y >= 2000):
            err("CHANGELOG.md:%d: %r has no real date" % (n, line))
        versions.append(m.group(1))
    if not versions or versions[0] != version:
        err("CHANGELOG.md: the first version heading is %r, not the package version %s" %
            (versions[0] if versions else None, version))


def code_lines(path):
    """(line number, code without // comments) of a C# file."""
    for n, line in enumerate(open(path, encoding="utf-8"), 1):
        yield n, line.split("//")[0]


def check_unity_code(root, assets, err):
    """Rules for the C# that only Unity compiles (nothing here can compile it)."""
    try:
        readme = open(os.path.join(root, "README.md"), encoding="utf-8").read()
    except OSError:
        readme = ""
    section = ""
    if NEVER_COMPILED in readme:
        section = readme.split(NEVER_COMPILED, 1)[1].split("\n## ", 1)[0]
    else:
        err("README.md: no section %r" % NEVER_COMPILED[3:])
    for a in assets:
        if not a.endswith(".cs"):
            continue
        uses_unity = False
        branch = []  # for each open #if: "new" (UNITY_2023_1_OR_NEWER), "old" (its #else), "-"
        for n, code in code_lines(os.path.join(root, a)):
            directive = code.strip()
            if directive.startswith("#if"):
                branch.append("new" if directive.split()[1:] == ["UNITY_2023_1_OR_NEWER"] else "-")
            elif directive.startswith("#el"):
                if branch:
                    branch[-1] = "old" if branch[-1] == "new" and directive == "#else" else "-"
            elif directive.startswith("#endif"):
                if branch:
                    branch.pop()
            if UNITY_CODE.search(code):
                uses_unity = True
            if OBSOLETE_FIND.search(code) and "old" not in branch:
                err("%s:%d: FindObjectOfType is obsolete from Unity 2023.1: use FindAnyObjectByType "
                    "under #if UNITY_2023_1_OR_NEWER, the old call only in its #else" % (a, n))
            if "Shader.Find" in code:
                err("%s:%d: Shader.Find: keep the primitive's own material (its pipeline's default) "
                    "and set its colour" % (a, n))
        if uses_unity and ("`%s`" % a) not in section:
            err("%s: uses UnityEngine/UnityEditor/NUnit but is not listed in README.md's %r" %
                (a, NEVER_COMPILED[3:]))


def check_binaries(root, errors, golden=None, platforms=("linux-x86_64",)):
    lib = os.path.join(root, BINARIES["linux-x86_64"][0])
    if os.path.exists(lib):
        with open(lib, "rb") as f:
            if f.read(4) != b"\x7fELF":
                errors.append("%s: not an ELF file" % BINARIES["linux-x86_64"][0])
                return
        readelf = shutil.which("readelf")
        if readelf:
            out = subprocess.run([readelf, "-d", lib], capture_output=True, text=True).stdout
            for needed in re.findall(r"\(NEEDED\).*\[([^\]]*)\]", out):
                if needed.startswith("libserialport"):
                    errors.append("%s needs %s: it must load it with dlopen" % (BINARIES["linux-x86_64"][0], needed))
        else:
            print("note: readelf not found; NEEDED not checked")
    if golden:
        for platform in platforms:
            gold = os.path.join(golden, platform)
            for dirpath, _, files in os.walk(gold):
                for f in files:
                    rel = os.path.relpath(os.path.join(dirpath, f), gold)
                    mine = os.path.join(root, rel)
                    if not os.path.exists(mine):
                        errors.append("%s: missing (its golden copy is in %s)" % (rel, platform))
                    elif open(mine, encoding="utf-8").read() != open(os.path.join(dirpath, f), encoding="utf-8").read():
                        errors.append("%s: differs from its golden copy (%s)" % (rel, platform))


def check_tarball(path, version, errors, golden=None, platforms=("linux-x86_64",)):
    with tempfile.TemporaryDirectory() as tmp:
        with tarfile.open(path, "r:gz") as tf:
            for m in tf.getmembers():
                if not (m.name == "package" or m.name.startswith("package/")):
                    errors.append("tarball: %s is outside package/" % m.name)
                    return
                if m.issym() or m.islnk() or ".." in m.name.split("/"):
                    errors.append("tarball: %s is a link or escapes" % m.name)
                    return
            tf.extractall(tmp)
        root = os.path.join(tmp, "package")
        check_tree(root, version, errors, need_binaries=True, platforms=platforms)
        check_binaries(root, errors, golden, platforms)
        if os.path.exists(os.path.join(root, "Build~")):
            errors.append("tarball: Build~ should not be shipped")


def rewrite_json(root, name, change):
    p = os.path.join(root, name)
    d = json.load(open(p, encoding="utf-8"))
    change(d)
    json.dump(d, open(p, "w", encoding="utf-8"), indent=2)


def replace_in(root, name, old, new):
    p = os.path.join(root, name)
    text = open(p, encoding="utf-8").read()
    if old not in text:
        raise RuntimeError("self-test: %r not in %s" % (old, name))
    open(p, "w", encoding="utf-8").write(text.replace(old, new))


def self_test(package, version):
    """Each broken copy must be reported; the intact copy must pass."""
    cases = {
        "intact": None,
        "missing meta": lambda r: os.remove(os.path.join(r, "Runtime/Core/Tracker.cs.meta")),
        "duplicate guid": lambda r: shutil.copy(os.path.join(r, "Runtime/Core/Tracker.cs.meta"),
                                                os.path.join(r, "Runtime/Core/Library.cs.meta")),
        "bad json": lambda r: open(os.path.join(r, "package.json"), "a").write("}"),
        "wrong version": lambda r: None,
        "asmdef without test constraint": lambda r: open(
            os.path.join(r, "Tests/Editor/Steadyhand.Tests.Editor.asmdef"), "w").write(
            '{"name": "Steadyhand.Tests.Editor", "references": [], "includePlatforms": ["Editor"], "autoReferenced": false}'),
        "orphan meta": lambda r: open(os.path.join(r, "Runtime/Gone.cs.meta"), "w").write(
            "fileFormatVersion: 2\nguid: 0123456789abcdef0123456789abcdef\n"),
        "orphan plugin meta": lambda r: (
            os.makedirs(os.path.join(r, "Runtime/Plugins/Linux/x86_64")),
            open(os.path.join(r, "Runtime/Plugins/Linux/x86_64/libsteadyhand.so.meta"), "w").write(
                "fileFormatVersion: 2\nguid: 0123456789abcdef0123456789abcdee\nPluginImporter:\n")),
        "UnityEngine in the plain layer": lambda r: open(
            os.path.join(r, "Runtime/Core/Library.cs"), "a").write("\nusing UnityEngine;\n"),
        "CMakeLists.txt at the root": lambda r: (
            open(os.path.join(r, "CMakeLists.txt"), "w").write("project(x)\n"),
            open(os.path.join(r, "CMakeLists.txt.meta"), "w").write(
                "fileFormatVersion: 2\nguid: 00112233445566778899aabbccddeeff\n")),
        "no changelogUrl": lambda r: rewrite_json(r, "package.json", lambda d: d.pop("changelogUrl")),
        "undated changelog": lambda r: replace_in(r, "CHANGELOG.md", " - 20", " - unreleased 20"),
        "unguarded FindObjectOfType": lambda r: open(
            os.path.join(r, "Runtime/Components/SteadyhandHand.cs"), "a").write(
            "\n// x\nclass X { object F() { return UnityEngine.Object.FindObjectOfType<X>(); } }\n"),
        "Shader.Find": lambda r: open(
            os.path.join(r, "Runtime/Components/SteadyhandHand.cs"), "a").write(
            "\nclass Y { object S = UnityEngine.Shader.Find(\"Standard\"); }\n"),
        "unlisted UnityEngine file": lambda r: replace_in(
            r, "README.md", "`Runtime/Components/SteadyhandHand.cs`", "SteadyhandHand"),
    }
    # The newer rules must be the ones that catch their breakage (not a side effect).
    expect = {
        "CMakeLists.txt at the root": "a build file where Unity imports it",
        "orphan plugin meta": "libsteadyhand.so.meta: orphaned",
        "no changelogUrl": "changelogUrl missing",
        "undated changelog": "is not '## [x.y.z] - YYYY-MM-DD'",
        "unguarded FindObjectOfType": "FindObjectOfType is obsolete",
        "Shader.Find": "Shader.Find",
        "unlisted UnityEngine file": "SteadyhandHand.cs: uses UnityEngine",
    }
    bad = 0
    self_test.count = len(cases)
    for name, breaker in cases.items():
        with tempfile.TemporaryDirectory() as tmp:
            root = os.path.join(tmp, "p")
            shutil.copytree(package, root,
                            ignore=shutil.ignore_patterns("*.so", "*.so.[0-9]*", "Build~", ".*"))
            if breaker:
                breaker(root)
            errors = []
            check_tree(root, "9.9.9" if name == "wrong version" else version, errors, need_binaries=False)
            caught = bool(errors)
            ok = caught == (breaker is not None or name == "wrong version") if name != "intact" else not caught
            shown = errors[0] if errors else "no problem found"
            if name in expect:
                hits = [e for e in errors if expect[name] in e]
                ok = ok and bool(hits)
                shown = hits[0] if hits else "expected %r among %s" % (expect[name], errors)
            print("%s self-test %-32s %s" % ("ok  " if ok else "FAIL", name, shown))
            bad += 0 if ok else 1
    return bad


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--package", required=True)
    ap.add_argument("--version", required=True)
    ap.add_argument("--tarball")
    ap.add_argument("--golden", help="the golden plugin metas (unity_plugin/Build~/golden_metas)")
    ap.add_argument("--windows", action="store_true", help="the tarball must hold Windows x64 too")
    ap.add_argument("--self-test", action="store_true")
    a = ap.parse_args()
    if a.self_test:
        bad = self_test(a.package, a.version)
        print("%d passed, %d failed" % (self_test.count - bad, bad))
        return 1 if bad else 0
    errors = []
    check_tree(a.package, a.version, errors, need_binaries=False)
    if a.tarball:
        platforms = ("linux-x86_64", "windows-x86_64") if a.windows else ("linux-x86_64",)
        check_tarball(a.tarball, a.version, errors, a.golden, platforms)
    for e in errors:
        print("error:", e)
    n = len(unity_assets(a.package))
    print("%s: %d assets with .meta checked, %d problem(s)%s" %
          (a.package, n, len(errors), "; tarball checked" if a.tarball else ""))
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
