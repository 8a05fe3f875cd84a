#!/usr/bin/env python3
"""Checks an installed steadyhand Godot addon: plugin.cfg and steadyhand.gdextension have
the sections and keys Godot needs, every path they name exists (for this platform), the
extension exports only its entry symbol, and resources named by scenes exist.
Usage: check_addon.py ADDON_DIR PROJECT_VERSION [--all-platforms]
(--all-platforms: a released addon; every library and dependency of every platform must exist)"""
import os
import re
import subprocess
import sys

failures = []


def check(cond, msg):
    if not cond:
        failures.append(msg)
    return cond


def read_cfg(path):
    sections, cur = {}, None
    with open(path, encoding="utf-8") as f:
        for line in f:
            line = line.strip()
            if not line or line.startswith(";"):
                continue
            m = re.fullmatch(r"\[([^\]]+)\]", line)
            if m:
                cur = sections.setdefault(m.group(1), {})
                continue
            k, sep, v = line.partition("=")
            check(sep and cur is not None, f"{path}: bad line {line!r}")
            if sep and cur is not None:
                cur[k.strip()] = v.strip()
    return sections


def unquote(v):
    check(len(v) >= 2 and v[0] == '"' and v[-1] == '"', f"not a quoted string: {v}")
    return v[1:-1]


addon, version = sys.argv[1], sys.argv[2]
all_platforms = "--all-platforms" in sys.argv[3:]

plugin = read_cfg(os.path.join(addon, "plugin.cfg"))
p = plugin.get("plugin", {})
for key in ("name", "description", "author", "version", "script"):
    check(key in p, f"plugin.cfg: [plugin] lacks {key}")
if "version" in p:
    check(unquote(p["version"]) == version, f"plugin.cfg version {p['version']} != {version}")
if "script" in p:
    check(os.path.isfile(os.path.join(addon, unquote(p["script"]))), "plugin.cfg script missing")

ext = read_cfg(os.path.join(addon, "steadyhand.gdextension"))
conf = ext.get("configuration", {})
check(unquote(conf.get("entry_symbol", '""')) == "steadyhand_gdext_init", "entry_symbol")
minimum = unquote(conf.get("compatibility_minimum", '""'))
check(minimum == "4.2", f"compatibility_minimum {minimum!r} (the 4.2 registration route)")
check(conf.get("reloadable", "false") == "false", "reloadable must stay false (no recreate_instance)")
libs = ext.get("libraries", {})
for tags in ("linux.single.x86_64", "windows.single.x86_64"):
    check(tags in libs, f"[libraries] lacks {tags}")
for tags, path in libs.items():
    check("single" in tags.split("."), f"{tags}: builds are single precision, tag it 'single'")
this = "linux.single.x86_64"
lib_path = os.path.join(addon, unquote(libs.get(this, '""')))
check(os.path.isfile(lib_path), f"{this} library {lib_path} missing after install")
deps = ext.get("dependencies", {})
ENTRY = r'\s*"([^"]+)"\s*:\s*"([^"]*)"\s*'


def dependency_files(tags):
    """The files of a [dependencies] entry: { "path": "", "path": "" }."""
    text = deps.get(tags, "")
    m = re.fullmatch(r"\{(" + ENTRY + r"(," + ENTRY + r")*)\}", text)
    if not check(m is not None, f"[dependencies] {tags} is not a dictionary of paths: {text!r}"):
        return []
    return [e.split(":")[0].strip().strip('"') for e in m.group(1).split(",")]


for tags in libs if all_platforms else [this]:
    if tags != this:
        check(os.path.isfile(os.path.join(addon, unquote(libs[tags]))), f"{tags} library missing")
    files = dependency_files(tags)
    check(any(os.path.basename(f).startswith(("libsteadyhand.so", "steadyhand.dll")) for f in files),
          f"[dependencies] {tags} does not name the core library")
    for f in files:
        check(os.path.isfile(os.path.join(addon, f)), f"dependency {f} missing")
for cls, icon in ext.get("icons", {}).items():
    icon_path = os.path.join(addon, unquote(icon))
    if check(os.path.isfile(icon_path), f"icon of {cls} missing"):
        with open(icon_path, encoding="utf-8") as f:
            check("<svg" in f.read(), f"icon of {cls} is not SVG")
check(os.path.isfile(os.path.join(addon, "doc_classes", "SteadyhandTracker.xml")), "doc_classes")
check(os.path.isfile(os.path.join(addon, "README.md")), "README.md")

# Only the entry symbol is exported.
if os.path.isfile(lib_path):
    out = subprocess.run(["nm", "-D", "--defined-only", lib_path], capture_output=True,
                         text=True, check=True).stdout
    syms = sorted(line.split()[-1] for line in out.splitlines() if line.strip())
    check(syms == ["steadyhand_gdext_init"], f"exported symbols: {syms}")
    needed = subprocess.run(["readelf", "-d", lib_path], capture_output=True, text=True).stdout
    check("$ORIGIN" in needed, "the extension must find its core library next to it ($ORIGIN)")

# res:// paths named by scenes and scripts exist inside the addon.
for root, _, files in os.walk(addon):
    for name in files:
        if name.endswith((".tscn", ".gd")):
            path = os.path.join(root, name)
            with open(path, encoding="utf-8") as f:
                for ref in re.findall(r'res://addons/steadyhand/([^"\)]+)', f.read()):
                    check(os.path.exists(os.path.join(addon, ref)), f"{path}: {ref} missing")

for f in failures:
    print("FAIL:", f)
print(f"{len(failures)} problem(s) in {addon}")
sys.exit(1 if failures else 0)
