"""Receives what steadyhand sends over VMC with python-osc (PyPI), a decoder nobody here
wrote, on 127.0.0.1, and checks it against docs/vmc.md.

Usage: receive_with_python_osc.py tpose|curl|sim|replay GOLDEN_SENDER STEADYHAND_CLI
  tpose   golden poses, both hands flat in the T-pose: identity on all 16 bones of each hand
  curl    the same with each index MCP flexed 90 degrees: IndexProximal turns about Unity's
          Z axis, negative for the right hand, positive for the left; every other bone identity
  sim     `steadyhand serve vmc sim:` for 1.5 s: 16 bones per hand bundle, OK and T in every
          status bundle, time tags advancing by 1/rate
  replay  a recording of sim: made with `steadyhand record`, served with `serve vmc replay:`
"""
import math
import os
import socket
import subprocess
import sys
import tempfile

from pythonosc import osc_bundle, osc_message

FINGERS = ["Thumb", "Index", "Middle", "Ring", "Little"]
PARTS = ["Proximal", "Intermediate", "Distal"]


def bone_names(side):
    return [side + "Hand"] + [side + f + p for f in FINGERS for p in PARTS]


failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL:", what)


def receive(sock, seconds, proc=None):
    """Datagrams until `seconds` pass with nothing new (or the process ends and the socket
    drains)."""
    out = []
    sock.settimeout(seconds)
    while True:
        try:
            data, _ = sock.recvfrom(65536)
        except socket.timeout:
            break
        out.append(data)
    return out


def parse(datagrams):
    """(timestamp, [(address, params)]) per datagram, through python-osc."""
    bundles = []
    for d in datagrams:
        check(osc_bundle.OscBundle.dgram_is_bundle(d), "every datagram is an OSC bundle")
        b = osc_bundle.OscBundle(d)
        msgs = []
        for c in b:
            check(isinstance(c, osc_message.OscMessage), "bundle elements are messages")
            msgs.append((c.address, c.params))
        bundles.append((b.timestamp, msgs))
    return bundles


def split(bundles):
    bones = {}
    status = []
    for ts, msgs in bundles:
        if msgs and msgs[0][0] == "/VMC/Ext/Bone/Pos":
            check(all(a == "/VMC/Ext/Bone/Pos" for a, _ in msgs), "a bone bundle holds bones only")
            check(len(msgs) == 16, "16 bones per hand bundle, got %d" % len(msgs))
            side = "Left" if msgs[0][1][0].startswith("Left") else "Right"
            check([p[0] for _, p in msgs] == bone_names(side),
                  "the bone names of the %s hand, in order" % side)
            for _, p in msgs:
                check(len(p) == 8 and isinstance(p[0], str) and
                      all(isinstance(v, float) for v in p[1:]),
                      "Bone/Pos is s + 7 floats: %r" % (p,))
            bones.setdefault(side, []).append((ts, {p[0]: p[1:] for _, p in msgs}))
        else:
            status.append((ts, msgs))
    return bones, status


def check_status(status, hands, idle_first=False):
    """Every status bundle has OK and T, and a tracker per hand sent. With idle_first, the
    ticks before the hand is tracked (the source still connecting) are liveness only
    (OK loaded 0, no tracker); after the first loaded tick, every tick is loaded."""
    loaded_seen = False
    for ts, msgs in status:
        addrs = [a for a, _ in msgs]
        check("/VMC/Ext/OK" in addrs and "/VMC/Ext/T" in addrs, "OK and T in %r" % addrs)
        ok = dict(msgs).get("/VMC/Ext/OK", [])
        check(len(ok) == 4 and ok[0] in (0, 1), "OK has 4 ints: %r" % (ok,))
        loaded = bool(ok and ok[0] == 1)
        if not loaded and idle_first and not loaded_seen:
            check(addrs.count("/VMC/Ext/Tra/Pos") == 0, "no tracker while idle: %r" % addrs)
            continue
        loaded_seen = True
        check(loaded, "OK says loaded: %r" % (ok,))
        check(addrs.count("/VMC/Ext/Tra/Pos") == hands, "a tracker per hand in %r" % addrs)
        check(isinstance(dict(msgs)["/VMC/Ext/T"][0], float), "T is a float")
    check(loaded_seen, "some tick is loaded")


def near(q, want, tol=1e-5):
    return all(abs(a - b) <= tol for a, b in zip(q, want))


def golden(case, sender):
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.bind(("127.0.0.1", 0))
    port = sock.getsockname()[1]
    subprocess.run([sender, str(port), case], check=True)
    bundles = parse(receive(sock, 1.0))
    check(len(bundles) == 3, "three datagrams: left bones, right bones, status")
    bones, status = split(bundles)
    check(sorted(bones) == ["Left", "Right"], "both hands: %r" % sorted(bones))
    check_status(status, 2)
    s = math.sqrt(0.5)
    for side, ticks in bones.items():
        for _, pose in ticks:
            for name, v in pose.items():
                q = v[3:7]
                want = (0.0, 0.0, 0.0, 1.0)
                if case == "curl" and name == side + "IndexProximal":
                    want = (0.0, 0.0, -s if side == "Right" else s, s)
                check(near(q, want), "%s %s: %r, expected %r" % (case, name, q, want))
            print("%s %s IndexProximal q = %r" % (case, side, pose[side + "IndexProximal"][3:7]))


def serve(source, cli, rate=50):
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4 << 20)
    sock.bind(("127.0.0.1", 0))
    port = sock.getsockname()[1]
    proc = subprocess.Popen([cli, "serve", "vmc", source, "--to", "127.0.0.1:%d" % port,
                             "--rate", str(rate), "--duration", "1.5"])
    datagrams = receive(sock, 1.0)
    check(proc.wait(timeout=30) == 0, "serve exits 0")
    bundles = parse(datagrams)
    bones, status = split(bundles)
    check(list(bones) == ["Right"], "the simulated right hand only: %r" % list(bones))
    check(len(status) >= 10, "at least 10 ticks in 1.5 s at %d Hz, got %d" % (rate, len(status)))
    check_status(status, 1, idle_first=True)
    # Time tags: consecutive ticks k/rate apart, k a whole number >= 1 (k > 1: a skipped tick).
    stamps = [ts for ts, _ in status]
    steps = [(b - a) * rate for a, b in zip(stamps, stamps[1:])]
    for k in steps:
        check(k > 0.999 and abs(k - round(k)) < 1e-3, "time tag step %.6f / rate" % k)
    print("ticks %d, bone bundles %d, time tag steps x rate: min %.6f max %.6f" %
          (len(status), len(bones.get("Right", [])), min(steps), max(steps)))
    # Bone bundles carry the same time tag as their tick's status bundle.
    tick_tags = set(stamps)
    check(all(ts in tick_tags for ts, _ in bones.get("Right", [])),
          "bone bundles share their tick's time tag")


def main():
    case, sender, cli = sys.argv[1], sys.argv[2], sys.argv[3]
    if case in ("tpose", "curl"):
        golden(case, sender)
    elif case == "sim":
        serve("sim:?motion=flex", cli)
    elif case == "replay":
        with tempfile.TemporaryDirectory() as d:
            rec = os.path.join(d, "session.shrec")
            subprocess.run([cli, "record", "sim:?motion=flex", "-o", rec, "--duration", "3"],
                           check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            serve("replay:" + rec, cli)
    else:
        sys.exit("unknown case " + case)
    print("%d passed, %d failed" % (0 if failures else 1, 1 if failures else 0))
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
