#!/usr/bin/env python3
"""Checks the Godot method bind hashes the extension pins (godot_plugin/src/godot_xr.hpp) and
the ones the fake engine serves (fake_godot.cpp) against Godot's own extension_api.json:
every pinned (class, method, hash) must be a method declared by that class with that hash in
each given API file that has XRHandTracker (4.3, 4.4), and the API files without it (4.2) are
the reason the extension asks nothing of this API before 4.3.
Usage: check_xr_hashes.py PINNED_HEADER FAKE_SOURCE API_JSON [API_JSON...]
(API_JSON of tools/fetch-godot-header.sh: build/godot-api/<version>/extension_api.json)"""
import json
import os
import re
import sys

TRIPLE = re.compile(r'\{\s*"(\w+)",\s*"(\w+)",\s*(\d+)\s*[,}]')

failures = []


def check(cond, msg):
    if not cond:
        failures.append(msg)
    return cond


def triples(path):
    with open(path, encoding="utf-8") as f:
        return [(c, m, int(h)) for c, m, h in TRIPLE.findall(f.read())]


header, fake, apis = sys.argv[1], sys.argv[2], sys.argv[3:]
pinned = triples(header)
served = triples(fake)
check(len(pinned) >= 13, f"{header}: only {len(pinned)} pinned methods found")
check(len(served) >= 13, f"{fake}: only {len(served)} methods found")
for t in pinned:
    check(t in served, f"pinned {t[0]}.{t[1]} {t[2]} is not served by the fake engine")

checked = 0
for api in apis:
    if not check(os.path.isfile(api), f"{api} missing: run tools/fetch-godot-header.sh"):
        continue
    with open(api, encoding="utf-8") as f:
        data = json.load(f)
    h = data["header"]
    version = f"{h['version_major']}.{h['version_minor']}"
    classes = {c["name"]: c for c in data["classes"]}
    if "XRHandTracker" not in classes:
        check(h["version_minor"] < 3, f"{version}: no XRHandTracker, yet 4.3 or newer")
        print(f"{version}: no XRHandTracker (the extension does not look the API up there)")
        continue
    checked += 1
    for source, table in (("pinned", pinned), ("fake", served)):
        for cls, method, want in table:
            c = classes.get(cls)
            if not check(c is not None, f"{version}: no class {cls} ({source})"):
                continue
            ms = [m for m in c.get("methods", []) if m["name"] == method]
            if check(ms, f"{version}: {cls} declares no {method} ({source})"):
                check(ms[0]["hash"] == want,
                      f"{version}: {cls}.{method} hash {ms[0]['hash']}, {source} has {want}")
    print(f"{version}: {len(pinned)} pinned hashes checked")
check(checked > 0, "no API file with XRHandTracker was checked")

for f in failures:
    print("FAIL:", f)
print(f"{len(failures)} problem(s)")
sys.exit(1 if failures else 0)
