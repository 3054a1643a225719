#!/usr/bin/env python3
"""Fault injection: SIGKILL a suite run at random moments, resume it, compare results.json.

  scripts/kill_resume.py [--suite scenarios/suites/smoke.yaml] [--kills 20] [--seed 1]
                         [--glassbench build/glassbench] [--work build/kill_resume]

A reference run is timed first, the moments each stage (render, estimate, evaluate, report) begins
read off the run folder as it grows. Then --kills moments are drawn (seeded), spread evenly over the
stages and uniform within each stage's duration; for each a fresh run is watched until its folder
shows that stage, killed with SIGKILL that long into it,
resumed with a different --jobs, and its results.json must be byte-identical to the reference's, with
no temporary file (*.tmp.*) left after the resume. Prints one line per kill and exits 1 on any
difference. Standard library only.
"""
import argparse
import os
import pathlib
import random
import shutil
import signal
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
STAGES = ["render", "estimate", "evaluate", "report"]


def stage_markers(run):
    """The stage a run folder shows to be in: the latest whose output has appeared."""
    if (run / "results.json").exists():
        return "done"
    if (run / "report").exists():
        return "report"
    if (run / "evaluation").exists():
        return "evaluate"
    if (run / "estimates").exists():
        return "estimate"
    return "render"


def run_args(glassbench, suite, out, jobs):
    return [glassbench, "run", str(suite), "--out", str(out), "--quiet", "--jobs", str(jobs)]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--suite", default=str(ROOT / "scenarios" / "suites" / "smoke.yaml"))
    parser.add_argument("--kills", type=int, default=20)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--glassbench", default=str(ROOT / "build" / "glassbench"))
    parser.add_argument("--work", default=str(ROOT / "build" / "kill_resume"))
    args = parser.parse_args()
    work = pathlib.Path(args.work)
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)

    # The reference, watched every 5 ms for the moment each stage begins.
    reference = work / "reference"
    begins = {}
    start = time.monotonic()
    child = subprocess.Popen(run_args(args.glassbench, args.suite, reference, 2),
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    while child.poll() is None:
        stage = stage_markers(reference)
        begins.setdefault(stage, time.monotonic() - start)
        time.sleep(0.005)
    total = time.monotonic() - start
    if child.returncode != 0:
        sys.exit("kill_resume: the reference run failed (exit %d)" % child.returncode)
    expected = (reference / "results.json").read_bytes()
    windows = []
    for i, stage in enumerate(STAGES):
        begin = begins.get(stage)
        if begin is None:
            continue
        later = [begins[s] for s in STAGES[i + 1:] + ["done"] if s in begins]
        windows.append((stage, begin, min(later) if later else total))
    print("kill_resume: reference %.2f s; stages %s" % (total, ", ".join(
        "%s %.2f-%.2f s" % w for w in windows)))

    rng = random.Random(args.seed)
    moments = []
    for k in range(args.kills):
        stage, begin, end = windows[k % len(windows)]
        moments.append((stage, rng.uniform(0.0, max(0.0, end - begin - 0.005))))
    failures = 0
    for k, (stage, moment) in enumerate(moments):
        run = work / ("kill%02d" % k)
        jobs = 1 + k % 2
        child = subprocess.Popen(run_args(args.glassbench, args.suite, run, jobs),
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        order = STAGES + ["done"]
        while child.poll() is None and order.index(stage_markers(run)) < order.index(stage):
            time.sleep(0.002)
        deadline = time.monotonic() + moment
        while child.poll() is None and time.monotonic() < deadline:
            time.sleep(0.002)
        seen = stage_markers(run)
        killed = child.poll() is None
        if killed:
            child.send_signal(signal.SIGKILL)
        child.wait()
        resumed = subprocess.run(run_args(args.glassbench, args.suite, run, 3 - jobs),
                                 stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        leftovers = [str(p.relative_to(run)) for p in run.rglob("*.tmp.*")]
        same = resumed.returncode == 0 and (run / "results.json").read_bytes() == expected
        ok = same and not leftovers
        failures += not ok
        print("kill %2d %5.2f s into %-8s (folder shows %-8s)%s: resume exit %d, results.json %s%s"
              % (k, moment, stage, seen, "" if killed else " [ended first]", resumed.returncode,
                 "identical" if same else "DIFFERENT",
                 "" if not leftovers else ", left " + " ".join(leftovers)))
        if ok:
            shutil.rmtree(run)
    print("kill_resume: %d of %d resumed runs identical to the reference" %
          (len(moments) - failures, len(moments)))
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
