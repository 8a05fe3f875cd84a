#!/usr/bin/env bash
# Formats (or with --check, checks) the C/C++ sources with clang-format 14.
set -euo pipefail
cd "$(dirname "$0")/.."
fmt=$(command -v clang-format-14 || true)
if [ -z "$fmt" ]; then
  echo "format.sh: clang-format-14 not found (Debian: apt-get install clang-format-14)" >&2
  exit 1
fi
files=$(git ls-files '*.c' '*.h' '*.cpp' '*.hpp')
if [ "${1:-}" = "--check" ]; then
  exec "$fmt" --dry-run --Werror $files
fi
exec "$fmt" -i $files
