#!/usr/bin/env bash
# Issue 17 part 2 (a): the unpacked Linux artifacts work on a machine without libserialport.
# In a private mount namespace the system's libserialport.so* files are covered by an empty file
# (bind mounts that only this namespace sees); the artifacts' files are copied into a fresh
# folder; then, with only those files:
#   - artifact_probe dlopen()s libsteadyhand from each artifact (SDK, Unity, Godot), runs sim:,
#     and opens the Yost emulator (the SDK's `steadyhand emulate yost` on a pty) with
#     transport=serialport: the pty shim's hit counter must be > 0 and the libserialport mapped
#     must be the artifact's own;
#   - the SDK's `steadyhand list` lists serial ports through the SDK's libserialport;
#   - the Godot extension loads (dlopen RTLD_NOW);
#   - with the artifact's libserialport removed too, sim: still works, transport=serialport is
#     refused with SH_ERROR_UNSUPPORTED "libserialport not found", and `list` says so (exit 3).
# Usage: isolated_run.sh PROBE UNPACKED_DIR VERSION   (UNPACKED_DIR: check_artifacts.py --work)
# Needs root and unshare(1) (util-linux). Where no mount namespace can be made the test fails,
# unless STEADYHAND_SKIP_NAMESPACE_TESTS=1 (then it reports itself skipped, exit 77).
set -uo pipefail
if [ "${1:-}" != "--inside" ]; then
  if [ "$(id -u)" -ne 0 ] || ! unshare --mount --propagation private true 2>/dev/null; then
    if [ "${STEADYHAND_SKIP_NAMESPACE_TESTS:-0}" = "1" ]; then
      echo "skipped: no mount namespace here (STEADYHAND_SKIP_NAMESPACE_TESTS=1)"
      exit 77
    fi
    echo "FAIL: cannot create a mount namespace (this test needs root and 'unshare --mount';"
    echo "      set STEADYHAND_SKIP_NAMESPACE_TESTS=1 to skip it where that is impossible)"
    exit 1
  fi
  exec unshare --mount --propagation private bash "$0" --inside "$@"
fi
shift
probe=$1 unpacked=$2 version=$3
fail() { echo "FAIL: $*"; exit 1; }

work=$(mktemp -d /tmp/steadyhand-isolated.XXXXXX)
emu_pid=""
cleanup() {
  if [ -n "$emu_pid" ]; then kill "$emu_pid" 2>/dev/null; wait "$emu_pid" 2>/dev/null; fi
  rm -rf "$work"
}
trap cleanup EXIT

# 1. Hide the system's libserialport (only in this namespace).
: >"$work/empty"
hidden=0
for f in /usr/lib/x86_64-linux-gnu/libserialport.so* /lib/x86_64-linux-gnu/libserialport.so*; do
  [ -e "$f" ] || continue
  real=$(readlink -f "$f")
  mountpoint -q "$real" 2>/dev/null && continue
  mount --bind "$work/empty" "$real" || fail "cannot cover $real"
  hidden=$((hidden + 1))
done
echo "ok: $hidden system libserialport file(s) covered in this namespace"
"$probe" --system-serialport-hidden || exit 1

# 2. Only the artifacts' files, copied into a fresh folder.
mkdir -p "$work/a"
for d in sdk-linux-x86_64 unity godot; do
  [ -d "$unpacked/$d" ] && cp -a "$unpacked/$d" "$work/a/$d"
done
sdk="$work/a/sdk-linux-x86_64/steadyhand-sdk-$version-linux-x86_64"
[ -x "$sdk/bin/steadyhand" ] || fail "no SDK tool in $sdk"
libs=("$sdk/lib/libsteadyhand.so.0")
[ -d "$work/a/unity" ] && libs+=("$work/a/unity/package/Runtime/Plugins/Linux/x86_64/libsteadyhand.so")
godot_bin="$work/a/godot/addons/steadyhand/bin/linux.x86_64"
[ -d "$godot_bin" ] && libs+=("$godot_bin/libsteadyhand.so.0")

# 3. The Yost emulator on a pty, from the SDK's tool.
ports="$work/ports"
mkdir -p "$ports"
"$sdk/bin/steadyhand" emulate yost --sensors 1 --link-dir "$ports" --duration 120 >"$work/emu.log" 2>&1 &
emu_pid=$!
for _ in $(seq 100); do [ -e "$ports/imu0" ] && break; sleep 0.05; done
[ -e "$ports/imu0" ] || { cat "$work/emu.log"; fail "the emulator made no $ports/imu0"; }

# 4. List ports with the SDK's tool (its libserialport: bin/../lib).
out=$("$sdk/bin/steadyhand" list 2>&1) || fail "steadyhand list: $out"
echo "$out" | grep -Eq "port\(s\), [0-9]+ Yost sensor\(s\)" || fail "steadyhand list said: $out"
echo "$out" | grep -q "libserialport: $sdk/bin/../lib/libserialport.so.0" ||
  fail "steadyhand list did not use the SDK's libserialport: $out"
echo "ok: steadyhand list: $(echo "$out" | tr '\n' ' ')"

# 5. Each artifact's library: sim:, the emulator through libserialport.
for lib in "${libs[@]}"; do
  echo "--- $lib"
  "$probe" "$(readlink -f "$lib")" "$ports/imu0" || fail "$lib"
done
if [ -d "$godot_bin" ]; then
  "$probe" --load "$godot_bin/libsteadyhand_godot.so" || fail "the Godot extension does not load"
fi

# 6. No libserialport at all: what still works, and the errors.
cp -a "$sdk" "$work/bare"
rm -f "$work/bare/lib/libserialport.so"*
"$probe" "$(readlink -f "$work/bare/lib/libsteadyhand.so.0")" "$ports/imu0" --no-serialport || exit 1
out=$("$work/bare/bin/steadyhand" list 2>&1)
rc=$?
if [ "$rc" -ne 3 ] || ! echo "$out" | grep -q "libserialport not found"; then
  fail "steadyhand list without libserialport: exit $rc: $out"
fi
echo "ok: steadyhand list without libserialport: exit 3, '$(echo "$out" | head -1)'"
echo "isolated run: every check passed"
