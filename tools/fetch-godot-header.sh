#!/usr/bin/env bash
# Fetches Godot's official GDExtension C header (gdextension_interface.h, MIT) from crates.io,
# where the `gdextension-api` crate ships it, and copies it where CMake looks by default:
#   <repo>/build/godot-api/<godot version>/gdextension_interface.h   (versions 4.1 ... 4.4)
# Beside each header goes the same version's extension_api.json (the engine's class API with
# the method bind hashes); tests/bindings/godot/check_xr_hashes.py compares the hashes the
# extension pins (godot_plugin/src/godot_xr.hpp) with it.
# The Godot addon (godot_plugin/) builds against the 4.3 copy; CMake only reads these files,
# it never downloads. Usage: tools/fetch-godot-header.sh [DEST_DIR]
# Needs cargo (rustup or Debian's cargo). Without it, the Godot part of the build is skipped.
set -euo pipefail

CRATE_VERSION="0.2.2"
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
dest="${1:-$repo/build/godot-api}"

if ! command -v cargo >/dev/null 2>&1; then
  echo "fetch-godot-header: cargo not found; the Godot addon will not be built" >&2
  exit 1
fi

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/src"
cat >"$work/Cargo.toml" <<TOML
[package]
name = "steadyhand-godot-header-fetch"
version = "0.0.0"
edition = "2021"
publish = false

[dependencies]
gdextension-api = "=$CRATE_VERSION"
TOML
: >"$work/src/lib.rs"

(cd "$work" && cargo fetch --quiet)

cargo_home="${CARGO_HOME:-$HOME/.cargo}"
crate_dir=""
for d in "$cargo_home"/registry/src/*/gdextension-api-"$CRATE_VERSION"; do
  if [ -d "$d" ]; then crate_dir="$d"; fi
done
if [ -z "$crate_dir" ]; then
  echo "fetch-godot-header: gdextension-api $CRATE_VERSION not found under $cargo_home/registry/src" >&2
  exit 1
fi

copied=0
for v in 4.1 4.2 4.3 4.4; do
  src="$crate_dir/versions/$v/res/gdextension_interface.h"
  if [ -f "$src" ]; then
    mkdir -p "$dest/$v"
    cp "$src" "$dest/$v/gdextension_interface.h"
    copied=$((copied + 1))
  fi
  api="$crate_dir/versions/$v/res/extension_api.json"
  if [ -f "$api" ]; then
    mkdir -p "$dest/$v"
    cp "$api" "$dest/$v/extension_api.json"
  fi
done
if [ "$copied" -eq 0 ]; then
  echo "fetch-godot-header: no gdextension_interface.h inside $crate_dir" >&2
  exit 1
fi
echo "fetch-godot-header: $copied header version(s) in $dest"
