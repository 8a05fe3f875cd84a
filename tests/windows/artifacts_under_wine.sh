#!/usr/bin/env bash
# The release artifacts with this Windows build's binaries, opened as a user would, the Windows
# half under Wine (what tools/package.sh does with release builds): the Linux half from the
# dev build beside it, the Windows half from this build, assembled, unpacked, each DLL loaded
# and the tool run under Wine. Usage:
#   artifacts_under_wine.sh SOURCE LINUX_BUILD WINDOWS_BUILD VERSION WORK LOADER.exe WINE_PREFIX
set -euo pipefail
src=$1 linux=$2 windows=$3 version=$4 work=$5 loader=$6 prefix=$7
if [ ! -f "$linux/CMakeCache.txt" ]; then
  echo "FAIL: no Linux build at $linux (the dev preset builds it first in tools/test.sh)"
  exit 1
fi
rm -rf "$work"
stage="$work/stage"
for c in sdk unity godot; do
  cmake --install "$linux" --component "$c" --prefix "$stage/linux-x86_64/$c" >/dev/null
done
for c in sdk godot; do
  cmake --install "$windows" --component "$c" --prefix "$stage/windows-x86_64/$c" >/dev/null
done
python3 "$src/tools/packaging/assemble.py" --source "$src" --version "$version" --out "$work/dist" \
  --platform "linux-x86_64=$stage/linux-x86_64" --platform "windows-x86_64=$stage/windows-x86_64"
python3 "$src/tests/package/check_artifacts.py" --source "$src" --version "$version" \
  --dist "$work/dist" --work "$work/unpacked" --platform linux-x86_64 --platform windows-x86_64 \
  --wine-loader "$loader" --wine-prefix "$prefix"
