#!/usr/bin/python3
"""Summarises a scripts/fuzz run: <out>/summary.md and summary.json from each harness's
<out>/<reader>/{log,time,rc,artifacts/}. Exits 1 when a harness crashed (or failed to run).

Usage: summarize.py --out DIR --corpus DIR --bin DIR --budget TEXT READER...
"""
import argparse
import json
import os
import re
import sys

# libFuzzer's artifact kinds that are findings (slow-unit- files are not).
FINDING_PREFIXES = ("crash-", "leak-", "timeout-", "oom-")


def executions(log):
    m = re.search(r"stat::number_of_executed_units: (\d+)", log)
    if m:
        return int(m.group(1))
    runs = re.findall(r"^#(\d+)\s", log, re.M)
    return int(runs[-1]) if runs else 0


def first_report(log):
    """The line that says what went wrong (sanitizer summary, harness message, libFuzzer)."""
    for pattern in (r"^SUMMARY: .*$", r"^fuzz harness: .*$", r"^==\d+== ERROR: .*$",
                    r"^ERROR: libFuzzer: .*$"):
        m = re.search(pattern, log, re.M)
        if m:
            return m.group(0).strip()
    return ""


def summarize(out, corpus, reader):
    d = os.path.join(out, reader)
    with open(os.path.join(d, "log"), errors="replace") as f:
        log = f.read()
    user, system, wall = (float(x) for x in open(os.path.join(d, "time")).read().split()[-3:])
    rc = int(open(os.path.join(d, "rc")).read())
    if rc == 72 and "libFuzzer: run interrupted" in log:
        rc = 0  # stopped by scripts/fuzz --cpu-seconds (libFuzzer's exit code for SIGINT)
    found = os.listdir(os.path.join(d, "artifacts"))
    artifacts = sorted(os.path.join(d, "artifacts", a) for a in found
                       if a.startswith(FINDING_PREFIXES))
    work = os.path.join(corpus, reader)
    files = [os.path.join(work, f) for f in os.listdir(work)] if os.path.isdir(work) else []
    return {
        "reader": reader,
        "cpu_seconds": round(user + system, 1),
        "wall_seconds": round(wall, 1),
        "executions": executions(log),
        "crashes": len(artifacts) if artifacts or rc == 0 else 1,
        "reproducers": artifacts,
        "report": first_report(log) if rc != 0 else "",
        "exit_code": rc,
        "corpus_files": len(files),
        "corpus_bytes": sum(os.path.getsize(f) for f in files),
        "log": os.path.join(d, "log"),
    }


def markdown(rows, budget):
    lines = ["# Fuzz run (%s per harness)" % budget, "",
             "| reader | CPU s | executions | crashes | corpus files | corpus bytes |",
             "|---|---:|---:|---:|---:|---:|"]
    for r in rows:
        lines.append("| %s | %.1f | %d | %d | %d | %d |" % (
            r["reader"], r["cpu_seconds"], r["executions"], r["crashes"], r["corpus_files"],
            r["corpus_bytes"]))
    for r in rows:
        if r["crashes"]:
            lines += ["", "**%s**: %s" % (r["reader"], r["report"] or "exit %d" % r["exit_code"])]
            lines += ["- reproducer: `%s`" % p for p in r["reproducers"]]
            lines.append("- log: `%s`" % r["log"])
    return "\n".join(lines) + "\n"


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--out", required=True)
    p.add_argument("--corpus", required=True)
    p.add_argument("--bin", required=True, help="directory of the <reader>_fuzz executables")
    p.add_argument("--budget", required=True, help='what each harness got, e.g. "600 s"')
    p.add_argument("readers", nargs="+")
    a = p.parse_args()
    rows = [summarize(a.out, a.corpus, r) for r in a.readers]
    text = markdown(rows, a.budget)
    with open(os.path.join(a.out, "summary.md"), "w") as f:
        f.write(text)
    with open(os.path.join(a.out, "summary.json"), "w") as f:
        json.dump({"budget_per_harness": a.budget, "harnesses": rows}, f, indent=2)
        f.write("\n")
    sys.stdout.write(text)
    crashed = [r for r in rows if r["crashes"]]
    for r in crashed:
        for path in r["reproducers"] or [r["log"]]:
            print("[fuzz] %s crashed: reproduce with %s %s" % (
                r["reader"], os.path.join(a.bin, r["reader"] + "_fuzz"), path))
    return 1 if crashed else 0


if __name__ == "__main__":
    sys.exit(main())
