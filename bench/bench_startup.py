"""How fast the command line starts, before and after issue 16, and where a batch should
stop running serially.

    .venv/bin/python bench/bench_startup.py [--before REV] [--repeats N]

Start-up: each command runs N times as a new process, the code of revision REV (default
main: its orchestration/ package, taken with git archive into a scratch folder) and this
checkout's in turn, on the same FMUs (ATTITUDE_FMU_DIR = this checkout's fmus/); best and
median wall time per command, and `python -X importtime` of `import orchestration.cli`
(its cumulative import time, best of N). The load average is printed before and after.

Break-even: a Monte Carlo of paper-tracking cut to 100 s, of n runs, serially
(run_batch(workers=0)) and on a new 2-worker LocalCluster (workers=2, start and stop
included), for a few n; a straight line through each gives the serial time above which the
cluster is faster, to compare with orchestration.batch.SERIAL_BELOW_S.
"""

import argparse
import io
import os
import re
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

from common import ROOT, header

COMMANDS = {
    "list": ["list"],
    "--help": ["--help"],
    "run, 1 s, figures": ["run", "problem1-euler", "--stop", "1", "--out", "{out}"],
    "run, 1 s, --no-plots": ["run", "problem1-euler", "--stop", "1", "--no-plots",
                             "--out", "{out}"],
}
BATCH_SIZES = (4, 16, 48)


def checkout_of(revision, folder):
    """The orchestration/ package of `revision`, extracted into `folder`."""
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", revision, "orchestration"],
                             capture_output=True, check=True).stdout
    with tarfile.open(fileobj=io.BytesIO(archive)) as tar:
        tar.extractall(folder)
    return folder


def wall_time(tree, arguments, out):
    environment = {**os.environ, "PYTHONPATH": str(tree), "ATTITUDE_FMU_DIR": str(ROOT / "fmus")}
    started = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "orchestration",
                           *[a.format(out=out) for a in arguments]], cwd=tree, env=environment,
                          capture_output=True, text=True)
    elapsed = time.perf_counter() - started
    return elapsed, done.returncode


def import_time(tree):
    """The cumulative import time of orchestration.cli (s), from python -X importtime."""
    done = subprocess.run([sys.executable, "-X", "importtime", "-c", "import orchestration.cli"],
                          cwd=tree, capture_output=True, text=True, check=True,
                          env={**os.environ, "PYTHONPATH": str(tree)})
    for line in done.stderr.splitlines():
        match = re.match(r"import time:\s+\d+ \|\s+(\d+) \| orchestration\.cli$", line)
        if match:
            return int(match.group(1)) * 1e-6
    raise RuntimeError("no orchestration.cli in the -X importtime output")


def startup(before, repeats):
    with tempfile.TemporaryDirectory() as scratch:
        trees = {"before": checkout_of(before, Path(scratch) / "before"), "after": ROOT}
        out = Path(scratch) / "out"
        print(f"\nstart-up, wall time of a new process (best / median of {repeats}); before = "
              f"{before} ({_short(before)}), after = this checkout")
        print(f"  {'command':<24} {'before':>17} {'after':>17}  after / before (best)")
        for name, arguments in COMMANDS.items():
            times = {"before": [], "after": []}
            for _ in range(repeats):
                for side, tree in trees.items():
                    if side == "before" and "--no-plots" in arguments:
                        continue        # an option the before code does not have
                    elapsed, status = wall_time(tree, arguments, out)
                    if status not in (0, 3):
                        raise RuntimeError(f"{side}: {arguments} exited with {status}")
                    times[side].append(elapsed)
            cells = [f"{min(t):6.3f} / {statistics.median(t):6.3f} s" if t else f"{'-':>17}"
                     for t in times.values()]
            ratio = (f"{min(times['after']) / min(times['before']):.2f}x"
                     if times["before"] else "")
            print(f"  {name:<24} {cells[0]:>17} {cells[1]:>17}  {ratio}")
        imports = {side: min(import_time(tree) for _ in range(repeats))
                   for side, tree in trees.items()}
        print(f"  -X importtime, import orchestration.cli: before {imports['before']:.3f} s, "
              f"after {imports['after']:.3f} s ({imports['after'] / imports['before']:.2f}x)")
        return imports


def _short(revision):
    return subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", revision],
                          capture_output=True, text=True).stdout.strip()


def break_even():
    from orchestration.batch import (SERIAL_BELOW_S, MonteCarloRanges, RunOptions,
                                     montecarlo_specs, run_batch)

    options = RunOptions(stop_time=100.0)
    print("\nbreak-even: Monte Carlo of paper-tracking, runs of 100 s, serial against a new "
          "2-worker LocalCluster (start and stop included)")
    points = {"serial": [], "cluster": []}
    for n in BATCH_SIZES:
        specs = montecarlo_specs("paper-tracking", n, 1, MonteCarloRanges())
        for name, workers in (("serial", 0), ("cluster", 2)):
            started = time.perf_counter()
            batch = run_batch("paper-tracking", specs, options, workers=workers)
            elapsed = time.perf_counter() - started
            assert len(batch.rows) == n
            points[name].append((n, elapsed))
        print(f"  {n:3d} runs: serial {points['serial'][-1][1]:6.2f} s, cluster "
              f"{points['cluster'][-1][1]:6.2f} s")
    lines = {name: _line(p) for name, p in points.items()}
    serial_start, serial_per_run = lines["serial"]
    cluster_start, cluster_per_run = lines["cluster"]
    if cluster_per_run >= serial_per_run:
        print(f"  the cluster is not faster per run here ({cluster_per_run * 1e3:.1f} ms against "
              f"{serial_per_run * 1e3:.1f} ms serially): serial wins at any size")
        return
    runs = (cluster_start - serial_start) / (serial_per_run - cluster_per_run)
    seconds = serial_start + serial_per_run * runs
    print(f"  serial {serial_start:.2f} s + {serial_per_run * 1e3:.1f} ms/run, cluster "
          f"{cluster_start:.2f} s + {cluster_per_run * 1e3:.1f} ms/run: the cluster is faster "
          f"above {runs:.0f} runs, {seconds:.1f} s of serial work (SERIAL_BELOW_S = "
          f"{SERIAL_BELOW_S:g} s)")


def _line(points):
    """Least-squares (intercept, slope) of [(x, y)]."""
    xs, ys = [p[0] for p in points], [p[1] for p in points]
    mx, my = statistics.fmean(xs), statistics.fmean(ys)
    slope = (sum((x - mx) * (y - my) for x, y in points)
             / sum((x - mx) ** 2 for x in xs))
    return my - slope * mx, slope


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--before", default="main", help="the revision to compare with")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--no-break-even", action="store_true")
    arguments = parser.parse_args()
    header("command-line start-up, before and after; batch break-even")
    startup(arguments.before, arguments.repeats)
    if not arguments.no_break_even:
        break_even()
    print(f"load at the end: {os.getloadavg()[0]:.2f}, {os.getloadavg()[1]:.2f}, "
          f"{os.getloadavg()[2]:.2f}")


if __name__ == "__main__":
    main()
