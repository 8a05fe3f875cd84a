#!/usr/bin/env python3
"""The Unity importer settings (.meta files) of the package's native plugins, generated when the
package is assembled (tools/package.sh) and checked against the committed golden copies in
golden_metas/<platform>/ (the Windows and Linux x64 ones; docs/packaging.md documents every
field). No binary is in git, so neither are these metas next to them: in the repository's
package they would be orphans.

  plugin_metas.py --write PACKAGE_ROOT --platform linux-x86_64 [--platform windows-x86_64]
      writes the metas of those platforms' binaries and of their folders into a staged package
      (every one must equal its golden copy: exit 1 otherwise)
  plugin_metas.py --check       generates every platform's metas and compares them with the goldens
  plugin_metas.py --update      rewrites the goldens (after a deliberate change; review the diff)

GUIDs are derived from the package-relative path (MD5 of "com.steadyhand.tracking:" + path), so
every build of every version gives each file the same GUID."""
import argparse
import hashlib
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
GOLDEN = os.path.join(HERE, "golden_metas")
PACKAGE_NAME = "com.steadyhand.tracking"

# Each platform: the folder of its binaries inside the package, the binaries, and the importer's
# names for it: the Editor's OS, the standalone player target ("Standalone: <name>", which the
# build settings call StandaloneLinux64 / StandaloneWin64) and its "Exclude <name>" key.
PLATFORMS = {
    "linux-x86_64": {
        "folder": "Runtime/Plugins/Linux/x86_64",
        "binaries": ["libsteadyhand.so", "libserialport.so"],
        "editor_os": "Linux",
        "standalone": "Linux64",
    },
    "windows-x86_64": {
        "folder": "Runtime/Plugins/Windows/x86_64",
        "binaries": ["steadyhand.dll"],
        "editor_os": "Windows",
        "standalone": "Win64",
    },
}
# Every standalone target the importer lists (the ones a platform does not use are disabled).
STANDALONES = ["Linux64", "OSXUniversal", "Win", "Win64"]


def guid(path):
    return hashlib.md5((PACKAGE_NAME + ":" + path).encode("utf-8")).hexdigest()


def folder_meta(path):
    return ("fileFormatVersion: 2\nguid: %s\nfolderAsset: yes\nDefaultImporter:\n"
            "  externalObjects: {}\n  userData: \n  assetBundleName: \n  assetBundleVariant: \n"
            % guid(path))


def plugin_meta(path, platform):
    p = PLATFORMS[platform]
    lines = [
        "fileFormatVersion: 2",
        "guid: %s" % guid(path),
        "PluginImporter:",
        "  externalObjects: {}",
        "  serializedVersion: 2",
        "  iconMap: {}",
        "  executionOrder: {}",
        "  defineConstraints: []",
        "  isPreloaded: 0",
        "  isOverridable: 0",
        "  isExplicitlyReferenced: 0",
        "  validateReferences: 1",
        "  platformData:",
        "  - first:",
        "      : Any",
        "    second:",
        "      enabled: 0",
        "      settings:",
        "        Exclude Editor: 0",
    ]
    for s in STANDALONES:
        lines.append("        Exclude %s: %d" % (s, 0 if s == p["standalone"] else 1))
    lines += [
        "  - first:",
        "      Any: ",
        "    second:",
        "      enabled: 0",
        "      settings: {}",
        "  - first:",
        "      Editor: Editor",
        "    second:",
        "      enabled: 1",
        "      settings:",
        "        CPU: x86_64",
        "        DefaultValueInitialized: true",
        "        OS: %s" % p["editor_os"],
    ]
    for s in STANDALONES:
        on = s == p["standalone"]
        lines += [
            "  - first:",
            "      Standalone: %s" % s,
            "    second:",
            "      enabled: %d" % (1 if on else 0),
            "      settings:",
            "        CPU: %s" % ("x86_64" if on else "None"),
        ]
    lines += ["  userData: ", "  assetBundleName: ", "  assetBundleVariant: "]
    return "\n".join(lines) + "\n"


def metas(platform):
    """{package-relative path of the .meta: text} for one platform (its folders included)."""
    p = PLATFORMS[platform]
    out = {}
    parts = p["folder"].split("/")
    for i in range(2, len(parts) + 1):  # Runtime/Plugins, Runtime/Plugins/<OS>, .../x86_64
        folder = "/".join(parts[:i])
        out[folder + ".meta"] = folder_meta(folder)
    for b in p["binaries"]:
        path = p["folder"] + "/" + b
        out[path + ".meta"] = plugin_meta(path, platform)
    return out


def golden(platform, rel):
    return os.path.join(GOLDEN, platform, rel)


def compare(platform):
    problems = []
    want = metas(platform)
    for rel, text in sorted(want.items()):
        g = golden(platform, rel)
        if not os.path.exists(g):
            problems.append("%s: no golden copy %s" % (rel, os.path.relpath(g, HERE)))
        elif open(g, encoding="utf-8").read() != text:
            problems.append("%s: differs from its golden copy golden_metas/%s/%s" % (rel, platform, rel))
    root = os.path.join(GOLDEN, platform)
    for dirpath, _, files in os.walk(root):
        for f in files:
            rel = os.path.relpath(os.path.join(dirpath, f), root).replace(os.sep, "/")
            if rel not in want:
                problems.append("golden_metas/%s/%s: not generated any more" % (platform, rel))
    return problems


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--write", metavar="PACKAGE_ROOT")
    ap.add_argument("--platform", action="append", choices=sorted(PLATFORMS))
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--update", action="store_true")
    a = ap.parse_args()
    if a.update:
        for platform in PLATFORMS:
            for rel, text in metas(platform).items():
                g = golden(platform, rel)
                os.makedirs(os.path.dirname(g), exist_ok=True)
                open(g, "w", encoding="utf-8").write(text)
        print("golden metas rewritten")
        return 0
    platforms = a.platform or sorted(PLATFORMS)
    problems = []
    for platform in platforms:
        problems += compare(platform)
    if a.write and not problems:
        for platform in platforms:
            for rel, text in metas(platform).items():
                dest = os.path.join(a.write, rel)
                binary = dest[:-5]
                if not (os.path.isdir(binary) or os.path.isfile(binary)):
                    problems.append("%s: no such file or folder in the staged package" % rel[:-5])
                    continue
                open(dest, "w", encoding="utf-8").write(text)
    for p in problems:
        print("error:", p)
    n = sum(len(metas(p)) for p in platforms)
    print("plugin metas: %d for %s, %d problem(s)" % (n, ", ".join(platforms), len(problems)))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
