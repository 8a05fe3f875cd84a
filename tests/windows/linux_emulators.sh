#!/usr/bin/env bash
# CTest fixture of the Wine driver tests: starts the Linux `steadyhand emulate yost` (one
# sensor on a pty, linked into the Wine prefix as COM<N>) and `steadyhand emulate natnet`
# (127.0.0.1, a free port), and writes what the Windows test needs into STATE:
#   yost_port COM<N>
#   natnet_uri natnet://127.0.0.1:<port>
#   linux_emulators.sh start CLI PREFIX COMNUM STATE
#   linux_emulators.sh stop  STATE
# Without CLI (no Linux build) it writes an empty STATE and the tests skip (fail in CI).
# Both emulators stop by themselves after 10 minutes, should the stop step never run.
set -uo pipefail
cmd=$1
if [ "$cmd" = stop ]; then
  state=$2
  for pidfile in "$state".yost.pid "$state".natnet.pid; do
    [ -f "$pidfile" ] || continue
    pid=$(cat "$pidfile")
    kill "$pid" 2>/dev/null
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null
    rm -f "$pidfile"
  done
  if [ -f "$state.link" ]; then rm -f "$(cat "$state.link")" "$state.link"; fi
  rm -f "$state"
  exit 0
fi
cli=$2 prefix=$3 comnum=$4 state=$5
: >"$state"
if [ -z "$cli" ] || [ ! -x "$cli" ]; then
  echo "linux_emulators: no Linux steadyhand at '$cli' (build the dev preset first); the Wine driver tests will skip"
  [ -n "${CI:-}" ] && exit 1
  exit 0
fi
# The prefix must exist before its dosdevices can hold the link.
"$(dirname "$0")/../../tools/wine-run.sh" --prefix "$prefix" cmd /c exit >/dev/null 2>&1 || true

wait_for() {  # FILE REGEX: the first match's group 1, within 15 s
  for _ in $(seq 150); do
    m=$(sed -nE "s/$2/\1/p" "$1" 2>/dev/null | head -n 1)
    if [ -n "$m" ]; then echo "$m"; return 0; fi
    sleep 0.1
  done
  return 1
}

"$cli" emulate yost --sensors 1 --motion slow_rotation --duration 600 >"$state.yost.log" 2>&1 &
echo $! >"$state.yost.pid"
pty=$(wait_for "$state.yost.log" '^sensor 0: (\/dev\/pts\/[0-9]+).*') || {
  echo "linux_emulators: the Yost emulator printed no pty:"; cat "$state.yost.log"; exit 1; }
link="$(realpath -m "$prefix")/dosdevices/com$comnum"
ln -sfn "$pty" "$link"
echo "$link" >"$state.link"
echo "yost_port COM$comnum" >>"$state"

"$cli" emulate natnet --port 0 --data-port 0 --duration 600 --quiet >"$state.natnet.log" 2>&1 &
echo $! >"$state.natnet.pid"
uri=$(wait_for "$state.natnet.log" '^client URI: (natnet:\/\/[0-9.:]+).*') || {
  echo "linux_emulators: the NatNet emulator printed no URI:"; cat "$state.natnet.log"; exit 1; }
echo "natnet_uri $uri" >>"$state"
echo "linux_emulators: Yost on $pty as COM$comnum, NatNet at $uri"
