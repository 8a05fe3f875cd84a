#!/usr/bin/env bash
# Formats (or with --check, checks) the C/C++ sources with clang-format 14.
set -euo pipefail
cd "$(dirname "$0")/.."
fmt=$(command -v clang-format-14 || command -v clang-format)
files=$(git ls-files '*.c' '*.h' '*.cpp' '*.hpp')
if [ "${1:-}" = "--check" ]; then
  exec "$fmt" --dry-run --Werror $files
fi
exec "$fmt" -i $files
