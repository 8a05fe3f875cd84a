#!/usr/bin/env bash
# Fails if a shipped Windows binary imports a DLL that is not part of Windows itself, i.e.
# one the user would have to ship or install (libstdc++-6.dll, libgcc_s_seh-1.dll,
# libwinpthread-1.dll, ...). The allowed list is kept tight (docs/windows.md):
#   KERNEL32.dll   the Win32 base API (files, serial ports, threads, clocks)
#   msvcrt.dll     the C runtime mingw-w64 links against (part of every Windows since 2000)
#   WS2_32.dll     Winsock 2 (NatNet, the pose outputs)
#   ADVAPI32.dll   the registry (the COM port list)
# and, for the Godot extension only, steadyhand.dll: our own library, shipped beside it in
# bin/windows.x86_64/ and named in the .gdextension's [dependencies].
#   check_dll_imports.sh OBJDUMP BINARY [EXTRA_ALLOWED_DLL...]
set -uo pipefail
objdump=$1 bin=$2
shift 2
allowed="kernel32.dll msvcrt.dll ws2_32.dll advapi32.dll"
for extra in "$@"; do allowed="$allowed $(echo "$extra" | tr 'A-Z' 'a-z')"; done
imports=$("$objdump" -p "$bin" | sed -nE 's/^\s*DLL Name: (.*)$/\1/p')
if [ -z "$imports" ]; then echo "FAIL $bin: no import table (objdump failed?)"; exit 1; fi
bad=0
for dll in $imports; do
  low=$(echo "$dll" | tr 'A-Z' 'a-z')
  if [[ " $allowed " == *" $low "* ]]; then echo "ok   $dll"; else echo "FAIL $dll is not a Windows system DLL"; bad=1; fi
done
echo "$(basename "$bin"): $(echo $imports)"
exit $bad
