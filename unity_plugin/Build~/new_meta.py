#!/usr/bin/env python3
"""Writes a .meta (random, then stable, GUID) for every file and folder of the Unity package
that has none. Run it after adding a file; commit the .meta with the file. Never rewrites an
existing .meta (GUIDs are how Unity references assets: changing one breaks references).
Native plugins are not in git: their folder Runtime/Plugins and its metas are made when the
package is assembled (plugin_metas.py, golden copies in golden_metas/), so this skips it."""
import os
import sys
import uuid

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

FOLDER = "fileFormatVersion: 2\nguid: {guid}\nfolderAsset: yes\nDefaultImporter:\n  externalObjects: {{}}\n  userData: \n  assetBundleName: \n  assetBundleVariant: \n"
SCRIPT = "fileFormatVersion: 2\nguid: {guid}\nMonoImporter:\n  externalObjects: {{}}\n  serializedVersion: 2\n  defaultReferences: []\n  executionOrder: 0\n  icon: {{instanceID: 0}}\n  userData: \n  assetBundleName: \n  assetBundleVariant: \n"
TEXT = "fileFormatVersion: 2\nguid: {guid}\nTextScriptImporter:\n  externalObjects: {{}}\n  userData: \n  assetBundleName: \n  assetBundleVariant: \n"
ASMDEF = "fileFormatVersion: 2\nguid: {guid}\nAssemblyDefinitionImporter:\n  externalObjects: {{}}\n  userData: \n  assetBundleName: \n  assetBundleVariant: \n"
PACKAGE = "fileFormatVersion: 2\nguid: {guid}\nPackageManifestImporter:\n  externalObjects: {{}}\n  userData: \n  assetBundleName: \n  assetBundleVariant: \n"
SCENE = "fileFormatVersion: 2\nguid: {guid}\nDefaultImporter:\n  externalObjects: {{}}\n  userData: \n  assetBundleName: \n  assetBundleVariant: \n"


def hidden(name):
    return name.startswith(".") or name.endswith("~")


def template(path, is_dir):
    name = os.path.basename(path)
    if is_dir:
        return FOLDER
    if name.endswith(".cs"):
        return SCRIPT
    if name.endswith(".asmdef"):
        return ASMDEF
    if name == "package.json":
        return PACKAGE
    if name.endswith(".unity"):
        return SCENE
    return TEXT


def walk(folder, within_sample):
    made = 0
    for name in sorted(os.listdir(folder)):
        path = os.path.join(folder, name)
        if name.endswith(".meta"):
            continue
        if os.path.relpath(path, ROOT).replace(os.sep, "/") == "Runtime/Plugins":
            continue  # assembled by plugin_metas.py, never in git
        is_dir = os.path.isdir(path)
        sample_root = within_sample or (folder.endswith("Samples~"))
        if hidden(name) and not (within_sample or name == "Samples~"):
            continue
        if name == "Samples~":
            made += walk(path, False)  # the folder itself has no .meta; its samples do
            continue
        meta = path + ".meta"
        if not os.path.exists(meta):
            with open(meta, "w") as f:
                f.write(template(path, is_dir).format(guid=uuid.uuid4().hex))
            print("wrote", os.path.relpath(meta, ROOT))
            made += 1
        if is_dir:
            made += walk(path, within_sample or sample_root)
    return made


if __name__ == "__main__":
    n = walk(ROOT, False)
    print(n, "meta file(s) written")
    sys.exit(0)
