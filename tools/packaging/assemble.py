#!/usr/bin/env python3
"""Writes the release artifacts from the install trees of one build per platform (standard
library only). tools/package.sh runs it on release builds; tests/package runs it on the dev
build's Linux binaries.

  assemble.py --source REPO --version X.Y.Z --out DIST --platform linux-x86_64=STAGE
              [--platform windows-x86_64=STAGE] [--skip godot]

A STAGE folder holds the `cmake --install BUILD --component C --prefix STAGE/C` trees of one
build: sdk/, unity/ (Linux) and godot/. Which file of a stage goes where is below; what each
artifact must hold is tools/packaging/manifest.json (checked here before anything is packed,
and again by tests/package/check_artifacts.py after unpacking). Archives are reproducible: sorted
entries, fixed times and owners. Writes DIST/SHA256SUMS last."""
import argparse
import gzip
import hashlib
import io
import json
import os
import shutil
import subprocess
import sys
import tarfile
import tempfile
import zipfile

HERE = os.path.dirname(os.path.abspath(__file__))
EPOCH = 315532800  # 1980-01-01, the earliest time a zip entry can carry
UNITY_LICENSES = ["LGPL-3.0.txt", "GPL-3.0.txt", "libserialport-copyright.txt", "MPL-2.0.txt",
                  "nlohmann-json-copyright.txt"]


class Fail(Exception):
    pass


def manifest():
    with open(os.path.join(HERE, "manifest.json"), encoding="utf-8") as f:
        return json.load(f)["artifacts"]


def expand(paths, version):
    return [p.replace("{version}", version) for p in paths]


def required(art, platforms, version):
    """The files an artifact must hold for the given platforms."""
    files = list(art.get("files", []))
    for p in platforms:
        files += art.get("platforms", {}).get(p, [])
    return expand(files, version)


def copy(src, dst):
    if not os.path.isfile(src):
        raise Fail("missing in the stage: %s" % src)
    os.makedirs(os.path.dirname(dst), exist_ok=True)
    shutil.copy2(src, dst)


def first(folder, names):
    for n in names:
        if os.path.isfile(os.path.join(folder, n)):
            return os.path.join(folder, n)
    raise Fail("none of %s in %s" % (", ".join(names), folder))


def check_tree(root, files, what):
    missing = [f for f in files if not os.path.lexists(os.path.join(root, f))]
    if missing:
        raise Fail("%s lacks %s" % (what, ", ".join(missing)))


def entries(root):
    out = []
    for dirpath, dirnames, filenames in os.walk(root):
        dirnames.sort()
        for n in dirnames + sorted(filenames):
            out.append(os.path.relpath(os.path.join(dirpath, n), root).replace(os.sep, "/"))
    return sorted(out)


def write_tgz(root, path):
    def norm(ti):
        ti.mtime = EPOCH
        ti.uid = ti.gid = 0
        ti.uname = ti.gname = ""
        if ti.isfile() or ti.isdir():
            ti.mode = 0o755 if (ti.isdir() or ti.mode & 0o111) else 0o644
        return ti

    buf = io.BytesIO()
    with tarfile.open(fileobj=buf, mode="w", format=tarfile.PAX_FORMAT) as tf:
        for rel in entries(root):
            tf.add(os.path.join(root, rel), arcname=rel, recursive=False, filter=norm)
    with open(path, "wb") as raw:
        with gzip.GzipFile(filename="", mode="wb", fileobj=raw, mtime=EPOCH) as gz:
            gz.write(buf.getvalue())


def write_zip(root, path):
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as zf:
        for rel in entries(root):
            full = os.path.join(root, rel)
            if os.path.islink(full):
                raise Fail("%s: a zip cannot hold the link %s" % (path, rel))
            info = zipfile.ZipInfo(rel + ("/" if os.path.isdir(full) else ""), (1980, 1, 1, 0, 0, 0))
            mode = 0o755 if os.path.isdir(full) or os.access(full, os.X_OK) else 0o644
            info.external_attr = ((0o040000 if os.path.isdir(full) else 0o100000) | mode) << 16
            if os.path.isdir(full):
                zf.writestr(info, b"")
            else:
                info.compress_type = zipfile.ZIP_DEFLATED
                with open(full, "rb") as f:
                    zf.writestr(info, f.read())


def unity(src, stages, version, work, out, arts):
    root = os.path.join(work, "unity", "package")
    pkg = os.path.join(src, "unity_plugin")
    os.makedirs(root)
    for e in sorted(os.listdir(pkg)):
        if e == "Build~" or e.startswith("."):
            continue
        s = os.path.join(pkg, e)
        if os.path.isdir(s):
            shutil.copytree(s, os.path.join(root, e))
        else:
            shutil.copy2(s, os.path.join(root, e))
    if os.path.exists(os.path.join(root, "Runtime", "Plugins")):
        raise Fail("unity_plugin/Runtime/Plugins exists in the source: binaries are never committed")
    for n in UNITY_LICENSES:
        copy(os.path.join(src, "licenses", n), os.path.join(root, "Licenses~", n))
    copy(os.path.join(src, "THIRDPARTY.md"), os.path.join(root, "Licenses~", "THIRDPARTY.md"))
    if "linux-x86_64" in stages:
        d = os.path.join(stages["linux-x86_64"], "unity", "Runtime", "Plugins", "Linux", "x86_64")
        for n in ("libsteadyhand.so", "libserialport.so"):
            copy(os.path.join(d, n), os.path.join(root, "Runtime/Plugins/Linux/x86_64", n))
    if "windows-x86_64" in stages:
        dll = first(os.path.join(stages["windows-x86_64"], "sdk", "bin"),
                    ["steadyhand.dll", "libsteadyhand.dll"])
        copy(dll, os.path.join(root, "Runtime/Plugins/Windows/x86_64/steadyhand.dll"))
    cmd = [sys.executable, os.path.join(pkg, "Build~", "plugin_metas.py"), "--write", root]
    for p in sorted(stages):
        cmd += ["--platform", p]
    if subprocess.run(cmd).returncode != 0:
        raise Fail("the Unity plugin metas differ from their golden copies")
    art = arts["unity"]
    check_tree(os.path.dirname(root), required(art, stages, version), "the Unity package")
    write_tgz(os.path.dirname(root), os.path.join(out, expand([art["archive"]], version)[0]))


def godot(src, stages, version, work, out, arts):
    top = os.path.join(work, "godot")
    addon = os.path.join(top, "addons", "steadyhand")
    base = stages.get("linux-x86_64") or stages["windows-x86_64"]
    shutil.copytree(os.path.join(base, "godot", "addons", "steadyhand"), addon, symlinks=False)
    for p, stage in stages.items():
        folder = {"linux-x86_64": "linux.x86_64", "windows-x86_64": "windows.x86_64"}[p]
        s = os.path.join(stage, "godot", "addons", "steadyhand", "bin", folder)
        d = os.path.join(addon, "bin", folder)
        if not os.path.isdir(s):
            raise Fail("missing in the stage: %s" % s)
        if not os.path.isdir(d):
            shutil.copytree(s, d, symlinks=False)
    art = arts["godot"]
    check_tree(top, required(art, stages, version), "the Godot addon")
    write_zip(top, os.path.join(out, expand([art["archive"]], version)[0]))


def sdk(src, stages, version, work, out, arts):
    for p, stage in sorted(stages.items()):
        art = arts["sdk-" + p]
        name = "steadyhand-sdk-%s-%s" % (version, p)
        top = os.path.join(work, "sdk-" + p)
        shutil.copytree(os.path.join(stage, "sdk"), os.path.join(top, name), symlinks=True)
        check_tree(top, required(art, [p], version), "the SDK for " + p)
        path = os.path.join(out, expand([art["archive"]], version)[0])
        (write_tgz if path.endswith(".tar.gz") else write_zip)(top, path)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--source", required=True)
    ap.add_argument("--version", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--platform", action="append", required=True, metavar="PLATFORM=STAGE")
    ap.add_argument("--skip", action="append", default=[], choices=["unity", "godot", "sdk"])
    a = ap.parse_args()
    stages = {}
    for spec in a.platform:
        p, _, stage = spec.partition("=")
        if p not in ("linux-x86_64", "windows-x86_64") or not os.path.isdir(stage):
            print("assemble: bad --platform %s (PLATFORM=STAGE, an existing folder)" % spec)
            return 2
        stages[p] = os.path.abspath(stage)
    arts = manifest()
    os.makedirs(a.out, exist_ok=True)
    for f in os.listdir(a.out):
        if f.startswith("steadyhand-") or f == "SHA256SUMS":
            os.remove(os.path.join(a.out, f))
    try:
        with tempfile.TemporaryDirectory() as work:
            for kind, fn in (("unity", unity), ("godot", godot), ("sdk", sdk)):
                if kind not in a.skip:
                    fn(os.path.abspath(a.source), stages, a.version, work, a.out, arts)
    except Fail as e:
        print("assemble: %s" % e)
        return 1
    sums = []
    for f in sorted(os.listdir(a.out)):
        if f.startswith("steadyhand-"):
            with open(os.path.join(a.out, f), "rb") as fh:
                sums.append("%s  %s\n" % (hashlib.sha256(fh.read()).hexdigest(), f))
    with open(os.path.join(a.out, "SHA256SUMS"), "w", encoding="utf-8") as fh:
        fh.writelines(sums)
    for line in sums:
        print("assemble: " + line.rstrip())
    return 0


if __name__ == "__main__":
    sys.exit(main())
