#!/usr/bin/env python3
"""Writes docs/robustness.md from the logs of one run of tools/robustness.sh.

Inputs in --dir: ledger.jsonl (one JSON object per line, written by the tests through
tests/common/robustness_log.hpp), ctest.xml (CTest's JUnit output: each test's verdict),
ctest.seconds, fuzz.status and fuzz_<target>/ (each fuzz run's libFuzzer log and corpus).
Nothing in the report is typed by hand: every figure comes from those files.
"""
import argparse
import datetime
import json
import os
import platform
import re
import subprocess
import sys
import xml.etree.ElementTree as ET


def run(cmd):
    try:
        return subprocess.run(cmd, capture_output=True, text=True, check=False).stdout.strip()
    except OSError:
        return ""


def scrub(text):
    """Temporary directories differ from run to run and name the machine's layout: hidden."""
    text = re.sub(r"/tmp/[^/\s'\"),]+", "<tmp>", text)
    return text.replace("|", "\\|").replace("\n", " ")


def read_ledger(path):
    entries, bad = [], 0
    if os.path.exists(path):
        with open(path, encoding="utf-8") as f:
            for line in f:
                line = line.strip()
                if not line:
                    continue
                try:
                    entries.append(json.loads(line))
                except json.JSONDecodeError:
                    bad += 1
    return entries, bad


def read_junit(path):
    """{test name: 'passed' | 'failed' | 'skipped'} and the total time."""
    verdicts = {}
    if not os.path.exists(path):
        return verdicts
    root = ET.parse(path).getroot()
    for case in root.iter("testcase"):
        name = case.get("name", "")
        if case.find("failure") is not None or case.get("status") == "fail":
            verdicts[name] = "failed"
        elif case.find("skipped") is not None or case.get("status") in ("notrun", "disabled"):
            verdicts[name] = "skipped"
        else:
            verdicts[name] = "passed"
    return verdicts


def read_fuzz(directory):
    runs = []
    status_path = os.path.join(directory, "fuzz.status")
    if not os.path.exists(status_path):
        return runs
    with open(status_path, encoding="utf-8") as f:
        for line in f:
            name, result, seeds = line.split()
            stats = {}
            log = os.path.join(directory, "fuzz_" + name, "fuzz.log")
            if os.path.exists(log):
                with open(log, encoding="utf-8", errors="replace") as lf:
                    for l in lf:
                        m = re.match(r"stat::(\w+):\s+(\d+)", l)
                        if m:
                            stats[m.group(1)] = int(m.group(2))
            corpus_dir = os.path.join(directory, "fuzz_" + name, "corpus")
            corpus = len(os.listdir(corpus_dir)) if os.path.isdir(corpus_dir) else 0
            artifacts_dir = os.path.join(directory, "fuzz_" + name, "artifacts")
            artifacts = len(os.listdir(artifacts_dir)) if os.path.isdir(artifacts_dir) else 0
            runs.append(dict(name=name, ok=result == "ok", seeds=int(seeds), corpus=corpus,
                             artifacts=artifacts, **stats))
    return runs


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dir", required=True)
    ap.add_argument("--seconds", type=int, required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()

    ledger, bad_lines = read_ledger(os.path.join(a.dir, "ledger.jsonl"))
    verdicts = read_junit(os.path.join(a.dir, "ctest.xml"))
    fuzz = read_fuzz(a.dir)
    ctest_seconds = ""
    p = os.path.join(a.dir, "ctest.seconds")
    if os.path.exists(p):
        ctest_seconds = open(p, encoding="utf-8").read().strip()

    faults = [e for e in ledger if e.get("kind") == "fault"]
    misuse = [e for e in ledger if e.get("kind") == "misuse"]
    n_pass = sum(1 for v in verdicts.values() if v == "passed")
    n_fail = sum(1 for v in verdicts.values() if v == "failed")
    n_skip = sum(1 for v in verdicts.values() if v == "skipped")

    def verdict(test):
        return verdicts.get(test, "not run by CTest")

    injected = sum(e["injected"] for e in faults)
    survived = sum(e["survived"] for e in faults if verdict(e["test"]) == "passed")
    measured_loss = [e["lost_samples"] for e in faults if e["lost_samples"] >= 0]
    lost = sum(measured_loss)
    misuse_ok = sum(1 for e in misuse if e["expected"] == e["result"] and verdict(e["test"]) == "passed")
    fuzz_execs = sum(r.get("number_of_executed_units", 0) for r in fuzz)
    fuzz_ok = sum(1 for r in fuzz if r["ok"])

    commit = run(["git", "rev-parse", "--short", "HEAD"])
    if run(["git", "status", "--porcelain", "--untracked-files=no"]):
        commit += " (with uncommitted changes)"
    clang = run(["clang-14", "--version"]).splitlines()
    gcc = run(["gcc", "--version"]).splitlines()
    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")

    o = []
    w = o.append
    w("# Robustness: fuzzing, faults and API misuse")
    w("")
    w("<!-- Generated by `bash tools/robustness.sh` (tools/robustness_report.py). Do not edit by hand: -->")
    w("<!-- run the command again; every figure below comes from its logs. -->")
    w("")
    w(f"Generated by `bash tools/robustness.sh {a.seconds}` on {now}, commit {commit}; "
      f"{os.cpu_count()} cores, Linux {platform.release()}, "
      f"{gcc[0] if gcc else 'gcc ?'} (ASan+UBSan tests), {clang[0] if clang else 'clang ?'} (libFuzzer).")
    w("")
    w("## Summary")
    w("")
    w("| | |")
    w("|---|---|")
    w(f"| fuzz targets | {len(fuzz)}, {fuzz_ok} finished clean (no crash, leak, timeout or OOM), "
      f"{fuzz_execs:,} executions in {a.seconds * len(fuzz)} s |")
    w(f"| faults injected end to end | {injected} in {len(faults)} kinds; survived {survived} "
      f"(expected status/event seen, nothing crashed or hung) |")
    w(f"| API misuse cases | {len(misuse)} checked, {misuse_ok} returned the documented result and message |")
    w(f"| recorded data lost | {lost} samples (measured in {len(measured_loss)} of the fault kinds; "
      f"the others do not record) |")
    w(f"| tests (ASan+UBSan build, label `robustness`) | {n_pass} passed, {n_fail} failed, {n_skip} skipped"
      + (f", {ctest_seconds} s wall" if ctest_seconds else "") + " |")
    if bad_lines:
        w(f"| unreadable ledger lines | {bad_lines} |")
    w("")
    w("CI runs the same tests on every commit (dev, ASan+UBSan and TSan builds, `tools/test.sh`) and each fuzz")
    w("target for 45 s with a minimum number of executions; this report is the longer, measured run.")
    w("")

    w("## Fuzzing")
    w("")
    w("libFuzzer (clang-14, `-fsanitize=fuzzer` with ASan+UBSan; the runtime is Debian's `libclang-rt-14-dev`),")
    w(f"{a.seconds} s per target, starting from the committed seeds in `tests/fuzz/corpus/`. Each target's")
    w("seeds and crash regressions are also replayed by every gcc build (`fuzz_corpus_*` tests).")
    w("")
    w("| target | parses | executions | exec/s | seeds → corpus | new units | peak RSS | result |")
    w("|---|---|---:|---:|---:|---:|---:|---|")
    parses = {
        "yost_decoder": "Yost 3-Space byte stream (resynchronising decoder)",
        "natnet_parser": "NatNet datagrams 3.0–4.2 (every message type)",
        "uri": "source URIs and their options",
        "recording_reader": "recording files (framing, CRC, JSON records)",
    }
    for r in fuzz:
        result = "clean" if r["ok"] else f"FAILED ({r['artifacts']} artifact(s))"
        w(f"| `{r['name']}` | {parses.get(r['name'], '')} | {r.get('number_of_executed_units', 0):,} | "
          f"{r.get('average_exec_per_sec', 0):,} | {r['seeds']} → {r['corpus']} | {r.get('new_units_added', 0)} | "
          f"{r.get('peak_rss_mb', 0)} MB | {result} |")
    w("")

    w("## Faults, end to end")
    w("")
    w("Each row is logged by the test that injected the fault, through the real transports (pseudo-terminals")
    w("for the Yost emulator, UDP on 127.0.0.1 for the NatNet emulator, real files and a private mount")
    w("namespace with a tiny or read-only tmpfs for recordings). *Survived*: the injections after which the")
    w("expected status or event was seen and everything kept working; counted only if the test passed.")
    w("*Lost*: samples received before the fault that are missing from the recording (— where the test does")
    w("not record).")
    w("")
    w("| area | fault | injected | survived | expected | observed | lost | test |")
    w("|---|---|---:|---:|---|---|---:|---|")
    for e in sorted(faults, key=lambda e: (e["area"], e["test"])):
        v = verdict(e["test"])
        surv = e["survived"] if v == "passed" else 0
        lost_cell = str(e["lost_samples"]) if e["lost_samples"] >= 0 else "—"
        w(f"| {e['area']} | {scrub(e['fault'])} | {e['injected']} | {surv} | {scrub(e['expected'])} | "
          f"{scrub(e['observed'])} | {lost_cell} | `{e['test']}` ({v}) |")
    w("")

    w("## API misuse")
    w("")
    w("Every case calls the public C API the wrong way and checks the documented result and that the")
    w("thread's message (`sh_get_last_error_message`) says what was wrong. The message column is what the")
    w("library said in this run.")
    w("")
    w("| call | documented | result | message | test |")
    w("|---|---|---|---|---|")
    for e in misuse:
        mark = "" if e["expected"] == e["result"] else " **(differs)**"
        w(f"| `{scrub(e['call'])}` | {e['expected']} | {e['result']}{mark} | {scrub(e['message'])} | "
          f"`{e['test']}` |")
    w("")

    w("## All tests of this run")
    w("")
    failed = sorted(t for t, v in verdicts.items() if v == "failed")
    skipped = sorted(t for t, v in verdicts.items() if v == "skipped")
    w(f"{n_pass} passed, {n_fail} failed, {n_skip} skipped (ASan+UBSan build, `ctest -L robustness`).")
    if failed:
        w("")
        w("Failed: " + ", ".join(f"`{t}`" for t in failed))
    if skipped:
        w("")
        w("Skipped: " + ", ".join(f"`{t}`" for t in skipped))
    w("")
    w("## Reproduce")
    w("")
    w("```")
    w("bash tools/install-deps.sh      # once")
    w(f"bash tools/robustness.sh {a.seconds}     # rewrites this file")
    w("bash tools/fuzz.sh 600           # longer fuzzing only")
    w("```")
    w("")
    with open(a.out, "w", encoding="utf-8") as f:
        f.write("\n".join(o))
    ok = n_fail == 0 and fuzz_ok == len(fuzz) and len(fuzz) > 0 and lost == 0 and misuse_ok == len(misuse)
    print(f"report: {len(fuzz)} fuzz targets ({fuzz_execs} executions), {injected} faults in {len(faults)} kinds "
          f"({survived} survived), {len(misuse)} misuse cases ({misuse_ok} as documented), lost {lost}, "
          f"tests {n_pass} passed / {n_fail} failed")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
