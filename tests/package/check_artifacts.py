#!/usr/bin/env python3
"""Opens each release artifact of DIST as a user would (issue 17, part 3), standard library
only:

  check_artifacts.py --source REPO --version X.Y.Z --dist DIST --work DIR
                     [--platform linux-x86_64] [--platform windows-x86_64] [--skip godot]

For each artifact of tools/packaging/manifest.json whose platforms are asked for: its checksum
is the one SHA256SUMS gives, it unpacks into an empty folder (no entry outside it, no link out of
it), every file the manifest names for those platforms is there, every native binary in it is one
the manifest names, and each Linux binary the manifest lists under "load" is dlopen()ed from
there in a fresh process (the SDK's tool also runs). Then the Unity tarball goes through
tests/bindings/csharp/check_unity_package.py (with the golden plugin metas) and the Godot addon
through tests/bindings/godot/check_addon.py. The unpacked folders stay in DIR/<artifact>/ for the
tests after this one (the consumer build, the namespace test).

Windows binaries: under Wine (check_windows): each DLL loaded from the unpacked folder by the
windows-cross build's sh_load_dll.exe, each program run with --version."""
import argparse
import hashlib
import json
import os
import shutil
import subprocess
import sys
import tarfile
import zipfile

BINARY_SUFFIXES = (".so", ".dll", ".exe", ".dylib")


def unpack(archive, dest):
    if os.path.exists(dest):
        shutil.rmtree(dest)
    os.makedirs(dest)
    real = os.path.realpath(dest)
    if archive.endswith((".tgz", ".tar.gz")):
        with tarfile.open(archive, "r:gz") as tf:
            for m in tf.getmembers():
                target = os.path.realpath(os.path.join(dest, m.name))
                if not target.startswith(real + os.sep):
                    raise SystemExit("%s: %s escapes the folder" % (archive, m.name))
                if m.issym() and not os.path.realpath(
                        os.path.join(os.path.dirname(target), m.linkname)).startswith(real + os.sep):
                    raise SystemExit("%s: link %s points outside" % (archive, m.name))
                if not (m.isfile() or m.isdir() or m.issym()):
                    raise SystemExit("%s: %s is not a file, folder or link" % (archive, m.name))
            tf.extractall(dest)
    else:
        with zipfile.ZipFile(archive) as zf:
            for n in zf.namelist():
                if not os.path.realpath(os.path.join(dest, n)).startswith(real + os.sep):
                    raise SystemExit("%s: %s escapes the folder" % (archive, n))
            zf.extractall(dest)
            for i in zf.infolist():  # zipfile drops the modes
                mode = (i.external_attr >> 16) & 0o777
                if mode and not i.is_dir():
                    os.chmod(os.path.join(dest, i.filename), mode)


def is_native(path):
    if os.path.islink(path) or not os.path.isfile(path):
        return False
    with open(path, "rb") as f:
        head = f.read(4)
    return head == b"\x7fELF" or head[:2] == b"MZ"


def load_in_fresh_process(path):
    """dlopen(RTLD_NOW) in a new interpreter with no LD_LIBRARY_PATH: what an engine does."""
    env = {k: v for k, v in os.environ.items() if k not in ("LD_LIBRARY_PATH", "LD_PRELOAD")}
    code = "import ctypes,sys; ctypes.CDLL(sys.argv[1], mode=ctypes.RTLD_LOCAL); print('ok')"
    p = subprocess.run([sys.executable, "-c", code, path], capture_output=True, text=True, env=env)
    return p.returncode == 0, (p.stdout + p.stderr).strip().splitlines()[-1:] or [""]


def wine_path(path):
    """A Linux path as Wine's programs see it (drive Z: is the Linux root)."""
    return "Z:" + os.path.abspath(path).replace("/", "\\")


def check_windows(a, name, dest, loads, runs, version, fail):
    """Each Windows binary of an unpacked artifact under Wine: every DLL loaded from its folder
    by a small loader (the core DLL also answers sh_get_version_string), every program run
    with --version."""
    if not a.wine_loader:
        fail("%s: windows-x86_64 needs --wine-loader (the windows-cross build's sh_load_dll.exe)"
             % name)
        return
    wine = [os.path.join(a.source, "tools", "wine-run.sh"), "--prefix", a.wine_prefix]
    for f in loads:
        args = [a.wine_loader, wine_path(os.path.join(dest, f))]
        if os.path.basename(f) == "steadyhand.dll":
            args.append("--version")
        r = subprocess.run(wine + args, capture_output=True, text=True, timeout=120)
        said = (r.stdout + r.stderr).strip().splitlines()
        ok = r.returncode == 0 and (len(args) == 2 or version in "\n".join(said))
        print("%s %s: Wine loads %s: %s" % ("ok  " if ok else "FAIL", name, f, said[-1] if said else ""))
        if not ok:
            fail("%s: %s does not load under Wine from the unpacked folder" % (name, f))
    for f in runs:
        r = subprocess.run(wine + [os.path.join(dest, f), "--version"], capture_output=True,
                           text=True, timeout=120)
        said = (r.stdout + r.stderr).strip()
        ok = r.returncode == 0 and version in said
        print("%s %s: Wine runs %s --version: %s" % ("ok  " if ok else "FAIL", name, f, said))
        if not ok:
            fail("%s: %s --version did not run under Wine or name %s" % (name, f, version))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--source", required=True)
    ap.add_argument("--version", required=True)
    ap.add_argument("--dist", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--platform", action="append")
    ap.add_argument("--skip", action="append", default=[])
    ap.add_argument("--wine-loader", help="sh_load_dll.exe of the windows-cross build")
    ap.add_argument("--wine-prefix", help="the Wine prefix to use (default: beside the loader)")
    a = ap.parse_args()
    platforms = a.platform or ["linux-x86_64"]
    v = a.version
    if a.wine_loader and not a.wine_prefix:
        a.wine_prefix = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(a.wine_loader))),
                                     "wine")
    with open(os.path.join(a.source, "tools", "packaging", "manifest.json"), encoding="utf-8") as f:
        arts = json.load(f)["artifacts"]
    sums = {}
    with open(os.path.join(a.dist, "SHA256SUMS"), encoding="utf-8") as f:
        for line in f:
            h, name = line.split()
            sums[name] = h
    failures = []
    checked = 0

    def fail(msg):
        failures.append(msg)
        print("FAIL:", msg)

    for key, art in sorted(arts.items()):
        kind = key.split("-")[0]
        if kind in a.skip:
            continue
        mine = [p for p in platforms if p in art.get("platforms", {})] or \
               ([art["platform"]] if art.get("platform") in platforms else [])
        if not mine:
            continue
        name = art["archive"].replace("{version}", v)
        archive = os.path.join(a.dist, name)
        if not os.path.isfile(archive):
            fail("%s: not in %s" % (name, a.dist))
            continue
        with open(archive, "rb") as f:
            if sums.get(name) != hashlib.sha256(f.read()).hexdigest():
                fail("%s: its SHA256SUMS line is missing or wrong" % name)
        dest = os.path.join(a.work, key)
        unpack(archive, dest)
        files = list(art.get("files", []))
        for p in mine:
            files += art.get("platforms", {}).get(p, [])
        files = [f.replace("{version}", v) for f in files]
        for f in files:
            if not os.path.lexists(os.path.join(dest, f)):
                fail("%s: %s missing" % (name, f))
        for dirpath, _, names in os.walk(dest):
            for n in names:
                rel = os.path.relpath(os.path.join(dirpath, n), dest).replace(os.sep, "/")
                if is_native(os.path.join(dest, rel)) and rel not in files:
                    fail("%s: native binary %s is not in the manifest" % (name, rel))
        for p in mine:
            loads = [f.replace("{version}", v) for f in art.get("load", {}).get(p, [])]
            runs = [f.replace("{version}", v) for f in art.get("run", {}).get(p, [])]
            if p == "windows-x86_64":
                check_windows(a, name, dest, loads, runs, v, fail)
                continue
            for f in loads:
                ok, said = load_in_fresh_process(os.path.join(dest, f))
                print("%s %s: dlopen %s: %s" % ("ok  " if ok else "FAIL", name, f, said[0]))
                if not ok:
                    fail("%s: %s does not load from the unpacked folder" % (name, f))
            for f in runs:
                r = subprocess.run([os.path.join(dest, f), "--version"], capture_output=True, text=True)
                said = (r.stdout + r.stderr).strip()
                print("%s %s: %s --version: %s" % ("ok  " if r.returncode == 0 else "FAIL", name, f, said))
                if r.returncode != 0 or v not in said:
                    fail("%s: %s --version did not run or name %s" % (name, f, v))
        print("%s %s: %d files named by the manifest checked (%s)" %
              ("ok  " if not failures else "FAIL", name, len(files), ", ".join(mine)))
        checked += 1
        if kind == "unity":
            cmd = [sys.executable, os.path.join(a.source, "tests/bindings/csharp/check_unity_package.py"),
                   "--package", os.path.join(a.source, "unity_plugin"), "--version", v,
                   "--tarball", archive, "--golden",
                   os.path.join(a.source, "unity_plugin", "Build~", "golden_metas")]
            if "windows-x86_64" in mine:
                cmd.append("--windows")
            if subprocess.run(cmd).returncode != 0:
                fail("%s: check_unity_package.py found problems" % name)
        if kind == "godot":
            cmd = [sys.executable, os.path.join(a.source, "tests/bindings/godot/check_addon.py"),
                   os.path.join(dest, "addons", "steadyhand"), v]
            if "windows-x86_64" in mine:
                cmd.append("--all-platforms")
            if subprocess.run(cmd).returncode != 0:
                fail("%s: check_addon.py found problems" % name)
    print("%d artifact(s) opened, %d problem(s)" % (checked, len(failures)))
    return 1 if failures or checked == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
