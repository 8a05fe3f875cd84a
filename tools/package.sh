#!/usr/bin/env bash
# Release artifacts, one command (issue 17 part 3): builds release binaries for linux-x86_64 and
# windows-x86_64 and writes dist/:
#   steadyhand-unity-X.Y.Z.tgz                   UPM tarball, both platforms, importer metas
#   steadyhand-godot-X.Y.Z.zip                   addons/steadyhand/ with both platforms
#   steadyhand-sdk-X.Y.Z-linux-x86_64.tar.gz     header, library, tool, CMake/pkg-config, docs
#   steadyhand-sdk-X.Y.Z-windows-x86_64.zip      the same for Windows
#   steadyhand-X.Y.Z-py3-none-manylinux_2_NN_x86_64.whl   the Python package (python/), tagged
#                                                 for the glibc its library needs
#   SHA256SUMS
# then checks the shipped binaries' dependencies and opens every artifact as a user would.
# Linux: preset package-linux (build/package-linux). Windows: preset windows-cross (mingw-w64 +
# Wine, PLATFORM.md section 9) when it exists and x86_64-w64-mingw32-g++-posix is installed;
# otherwise this fails and says why. `--linux-only` writes dist/linux-only/ with the Linux half
# only (for trying the Linux artifacts; not a release). docs/packaging.md has the details.
# Environment: STEADYHAND_JOBS (default 2).
set -euo pipefail
cd "$(dirname "$0")/.."
linux_only=0
for a in "$@"; do
  case "$a" in
    --linux-only) linux_only=1 ;;
    -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
    *) echo "package.sh: unknown argument $a (--linux-only)" >&2; exit 2 ;;
  esac
done
jobs=${STEADYHAND_JOBS:-2}
version=$(sed -nE 's/^project\(steadyhand VERSION ([0-9]+\.[0-9]+\.[0-9]+).*/\1/p' CMakeLists.txt)
[ -n "$version" ] || { echo "package.sh: no project version in CMakeLists.txt" >&2; exit 1; }
say() { echo "=== package.sh: $*"; }
die() { echo "package.sh: $*" >&2; exit 1; }

# The Windows half must be possible before anything is built (fail early, fake nothing).
has_windows_preset=0
if cmake --list-presets=configure 2>/dev/null | grep -q '"windows-cross"'; then has_windows_preset=1; fi
if [ "$linux_only" = 0 ]; then
  [ "$has_windows_preset" = 1 ] ||
    die "no 'windows-cross' CMake preset in CMakePresets.json: the Windows half cannot be built (the mingw cross build adds it; use --linux-only to make the Linux half alone)"
  command -v x86_64-w64-mingw32-g++-posix >/dev/null ||
    die "x86_64-w64-mingw32-g++-posix not found (apt-get install g++-mingw-w64-x86-64-posix wine64; PLATFORM.md section 9)"
fi
[ -f build/godot-api/4.3/gdextension_interface.h ] || bash tools/fetch-godot-header.sh ||
  die "the Godot addon needs Godot's header (tools/fetch-godot-header.sh, which needs cargo)"

stage=build/package-stage
rm -rf "$stage"
say "linux-x86_64: release build (preset package-linux)"
cmake --preset package-linux >/dev/null
cmake --build --preset package-linux -j "$jobs"
for c in sdk unity godot; do
  cmake --install build/package-linux --component "$c" --prefix "$stage/linux-x86_64/$c" >/dev/null
done
platforms=(--platform "linux-x86_64=$stage/linux-x86_64")
check=(--platform linux-x86_64)
if [ "$linux_only" = 0 ]; then
  say "windows-x86_64: release build (preset windows-cross)"
  cmake --preset windows-cross >/dev/null
  cmake --build --preset windows-cross -j "$jobs"
  wbuild=build/windows-cross  # the preset's binaryDir (base: build/${presetName})
  for c in sdk godot; do
    cmake --install "$wbuild" --component "$c" --prefix "$stage/windows-x86_64/$c" >/dev/null
  done
  platforms+=(--platform "windows-x86_64=$stage/windows-x86_64")
  check+=(--platform windows-x86_64 --wine-loader "$wbuild/bin/sh_load_dll.exe"
          --wine-prefix "$wbuild/wine")
fi

say "python wheel (pip wheel ./python: scikit-build-core builds the library again)"
wvenv="$stage/wheel-venv"
python3 -m venv "$wvenv"
"$wvenv/bin/pip" install -q --disable-pip-version-check wheel
"$wvenv/bin/pip" wheel -q --disable-pip-version-check --no-deps -w "$stage/wheel" ./python
mkdir -p "$stage/wheel/unpacked"
"$wvenv/bin/python" -m zipfile -e "$stage"/wheel/steadyhand-*.whl "$stage/wheel/unpacked"

say "the shipped binaries' dependencies"
mapfile -t shipped < <(find "$stage" -path "$stage/wheel-venv" -prune -o -type f \( -name '*.so*' -o -name '*.dll' -o -name '*.exe' -o -path '*/bin/steadyhand' \) -print | sort)
deps=$(python3 tests/package/check_deps.py --readme README.md "${shipped[@]}") || { echo "$deps"; exit 1; }
echo "$deps"
glibc=$(echo "$deps" | sed -nE 's/^minimum glibc: ([0-9]+)\.([0-9]+) .*/\1_\2/p')
[ -n "$glibc" ] || die "check_deps.py printed no minimum glibc"

out=dist
[ "$linux_only" = 1 ] && out=dist/linux-only
say "artifacts -> $out/"
python3 tools/packaging/assemble.py --source . --version "$version" --out "$out" "${platforms[@]}"
# The wheel, tagged for the glibc its library really needs (PEP 600's manylinux_X_Y), beside the
# artifacts and in SHA256SUMS.
"$wvenv/bin/python" -m wheel tags --remove --platform-tag "manylinux_${glibc}_x86_64" \
  "$stage"/wheel/steadyhand-*.whl >/dev/null
cp "$stage"/wheel/steadyhand-*manylinux_"${glibc}"_x86_64.whl "$out/"
(cd "$out" && sha256sum -- * | grep -v ' SHA256SUMS$' >SHA256SUMS.new && mv SHA256SUMS.new SHA256SUMS)
say "opening each artifact as a user would"
python3 tests/package/check_artifacts.py --source . --version "$version" --dist "$out" \
  --work build/package-unpacked "${check[@]}"
say "done: $(ls "$out" | tr '\n' ' ')"
