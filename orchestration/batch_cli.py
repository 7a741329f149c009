"""The batch commands of the command line: sweep and montecarlo.

cli.py adds them to its parser with add_batch_commands(commands):
`attitude-fmu sweep|montecarlo ...` (or `python -m orchestration sweep|montecarlo ...`).

Both write into --out (default results/<scenario>-<command>/):
  runs.csv        one row per run (orchestration.batch: parameters, seed, status, reason,
                  metrics, FMU messages), sorted by run index
  runs.parquet    the same, when pyarrow can be imported
  batch.json      the command, its options, the counts, the wall time and the workers
  histograms.png, scatter.png   the summary figures (orchestration.batch_plots); none when
                  no run completed (the output says so)
A bad option that would fail every run (a --vary, --omega, --tau or --stop that cannot
be, a stop time off the step grid) is argparse's error, status 2, before any run. Without
--workers a short batch runs serially (orchestration.batch.SERIAL_BELOW_S), and the
summary line says where the runs went and why. Progress goes to stderr: a tqdm bar with ETA on a terminal, otherwise plain lines (about
every 10 % of the runs, at most a minute apart) that logs keep readable. Ctrl-C stops the
batch, writes the finished runs and exits with status 130 (while a local cluster starts, a
few seconds, Ctrl-C is ignored: press it again once the runs are under way).
"""

import json
import math
import sys
import time
from pathlib import Path

from .arguments import (check_experiment, counting_number, natural_number, parsed_by,
                        positive_float)
from .interfaces import COUPLINGS, DEFAULT_RTOL, ENGINES, FMI_VERSIONS, INTERFACES, SOLVERS
from .scenario import ORDERINGS

EXIT_INTERRUPTED = 130
PROGRESS_MODES = ("auto", "bar", "lines", "none")
LINE_FRACTION = 0.1     # a progress line every tenth of the runs ...
LINE_INTERVAL = 60.0    # ... or after this many seconds without one


def add_batch_commands(subparsers):
    """Add the sweep and montecarlo commands to `subparsers` (argparse's add_subparsers());
    each sets `command` to the function that runs it and returns the exit status."""
    sweep = subparsers.add_parser(
        "sweep", help="run a scenario over a grid of parameter values",
        description="Run SCENARIO once for every combination of the --vary values (the "
                    "last --vary changing fastest) and write one row per run: its "
                    "parameters, status (ok, discard, error) with the reason, final "
                    "attitude error, peak |M_c|, settling time and Lyapunov rate residual.",
        epilog="Exit status: 0 when every run has its row (whatever its status), "
               f"{EXIT_INTERRUPTED} after Ctrl-C (the finished runs are written), 1 when the "
               "batch cannot start (bad parameters or FMUs, an unreachable scheduler), 2 for "
               "a bad option (before any run).")
    sweep.add_argument("scenario", metavar="SCENARIO",
                       help="a scenario name (see 'list') or a folder holding SystemStructure.ssd")
    sweep.add_argument("--vary", action="append", required=True, default=None,
                       type=parsed_by(_vary),
                       metavar="COMPONENT.VARIABLE=START:STOP:COUNT",
                       help="COUNT values evenly spaced from START to STOP (SI units, "
                            "radians), or =A,B,C for a list (e.g. enumeration items); repeat "
                            "for a grid")
    _common_options(sweep)
    sweep.set_defaults(command=_sweep, parser=sweep)

    mc = subparsers.add_parser(
        "montecarlo", help="run a scenario from random starts and parameters",
        description="Run SCENARIO --runs times with a start attitude uniform on SO(3), "
                    "start rates, τ and an inertia error of the controller's model drawn "
                    "uniformly (run i of seed S draws from numpy default_rng([S, i, k]), so "
                    "the same seed gives the same rows whatever the number of workers).",
        epilog="Exit status: 0 when every run has its row (whatever its status), "
               f"{EXIT_INTERRUPTED} after Ctrl-C (the finished runs are written), 1 when the "
               "batch cannot start (bad parameters or FMUs, an unreachable scheduler), 2 for "
               "a bad option (before any run).")
    mc.add_argument("scenario", metavar="SCENARIO",
                    help="a scenario name (see 'list') or a folder holding SystemStructure.ssd")
    mc.add_argument("--runs", type=counting_number, required=True, metavar="N",
                    help="number of runs")
    mc.add_argument("--seed", type=natural_number, required=True, metavar="S",
                    help="seed of the draws (a whole number >= 0)")
    mc.add_argument("--attitude", choices=("uniform", "scenario"), default="uniform",
                    help="start attitude: uniform on SO(3) relative to the reference frame, "
                         "in the plant's parameter set (default), or the scenario's")
    mc.add_argument("--omega", default="-0.01:0.01", type=parsed_by(_omega), metavar="LO:HI",
                    help="each axis of plant.omega_start uniform in [LO, HI] rad/s "
                         "(default -0.01:0.01); 'none' keeps the scenario's")
    mc.add_argument("--tau", default="none", type=parsed_by(_tau), metavar="LO:HI",
                    help="controller.tau uniform in [LO, HI] s (default none: the "
                         "scenario's)")
    mc.add_argument("--inertia-error", default="0.1", type=parsed_by(_inertia_error),
                    metavar="E",
                    help="each element of the controller's J times (1 + ε), ε uniform in "
                         "[-E, E], symmetric (default 0.1); 'none' keeps the scenario's")
    _common_options(mc)
    mc.set_defaults(command=_montecarlo, parser=mc)


def add_interface_options(parser):
    """--interface, --solver, --rtol, --fmi: of run, sweep and montecarlo."""
    parser.add_argument("--interface", choices=INTERFACES, default="co-simulation",
                        help="co-simulation (the default: fixed communication steps, torque held) "
                             "or model-exchange (the FMUs' states integrated as one continuous "
                             "system, the connections evaluated at every instant)")
    parser.add_argument("--solver", choices=SOLVERS, default="cvode",
                        help="model exchange: CVode (the default) or a scipy solve_ivp method")
    parser.add_argument("--rtol", type=positive_float, default=DEFAULT_RTOL, metavar="R",
                        help=f"model exchange: the solver's relative tolerance (default {DEFAULT_RTOL:g})")
    parser.add_argument("--fmi", type=int, choices=FMI_VERSIONS, metavar="2|3",
                        help="the edition of the project's FMUs the scenario runs: FMI 2.0 (fmus/) or "
                             "3.0 (fmus/fmi3/; the two-FMU master then couples by hold only); default: "
                             "the FMUs the scenario holds as they are, else 2")


def add_coupling_options(parser, batch):
    """--coupling, --engine, --tolerance of co-simulation: of run (engine master by default)
    and, with batch, of sweep and montecarlo (engine auto by default)."""
    parser.add_argument("--coupling", choices=COUPLINGS, default="hold",
                        help="how the torque is applied over a communication step: held at its "
                             "value at t_k (hold, the default), interpolated with the controller's "
                             "derivative dM_c/dt (derivatives, an O(H^2) error) or with the slope "
                             "of the last two points (extrapolate)")
    engines, default = (ENGINES + ("auto",), "auto") if batch else (ENGINES, "master")
    parser.add_argument("--engine", choices=engines, default=default,
                        help="who runs the plant-controller pair: the two FMUs under the fmpy "
                             "master (master) or the AttitudeLoop FMU, which makes the same "
                             "exchange in C (loop; Gauss-Seidel only, the same results"
                             + ("; auto, the default: loop where the scenario and the ordering "
                                "allow it, about 2x the runs/s)" if batch else "); default: master"))
    parser.add_argument("--tolerance", type=positive_float, metavar="RTOL",
                        help="relative tolerance for the FMUs' fmi2SetupExperiment: the plant then "
                             "integrates each step with error-controlled Dormand-Prince 5(4) steps "
                             "to it (default: none, fixed RK4 steps of internalStep)")


def interface_arguments(arguments):
    """The run() keywords of --interface, --solver, --rtol, or of --coupling and --tolerance
    for co-simulation (--fmi goes to the master: master_arguments)."""
    if arguments.interface == "co-simulation":
        return {"coupling": arguments.coupling or "hold", "tolerance": arguments.tolerance}
    return {"solver": arguments.solver, "rtol": arguments.rtol}


def engine_arguments(arguments):
    """The engine of --engine for co-simulation (none for model exchange), auto resolved."""
    return {"engine": arguments.engine} if arguments.interface == "co-simulation" else {}


def master_arguments(arguments):
    """The keywords of --fmi for a master's constructor."""
    return {"fmi": arguments.fmi}


def _resolve_engine(arguments, scenario):
    """--engine auto as loop when the scenario is the plant-controller pair and the ordering
    Gauss-Seidel, else master."""
    from .loop_engine import runs_in_loop

    if arguments.engine == "auto":
        ordering = arguments.ordering or scenario.ordering
        arguments.engine = "loop" if ordering == "gauss-seidel" and runs_in_loop(scenario) else "master"


def _common_options(parser):
    add_interface_options(parser)
    parser.add_argument("--set", action="append", default=[], metavar="COMPONENT.VARIABLE=VALUE",
                        help="override a parameter of every run (SI units); may be repeated")
    parser.add_argument("--step", type=positive_float, metavar="H",
                        help="communication step in s (default: the scenario's)")
    parser.add_argument("--stop", type=positive_float, metavar="T",
                        help="stop time in s (default: the scenario's)")
    parser.add_argument("--ordering", choices=ORDERINGS,
                        help="exchange order (default: the scenario's)")
    add_coupling_options(parser, batch=True)
    parser.add_argument("--record-interval", type=counting_number, metavar="N",
                        help="record every N-th communication point, which the metrics are "
                             "computed from (default: the scenario's)")
    parser.add_argument("--workers", type=natural_number, metavar="N",
                        help="worker processes of the local Dask cluster, one thread each; 0 "
                             "runs serially in this process (default: serially when the "
                             "batch is short enough that a cluster would not pay for its "
                             "start, else one worker per core)")
    parser.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                        help="use this running Dask cluster as it is instead of a local one "
                             "(its workers need this package and fmpy; the FMUs are sent)")
    parser.add_argument("--chunk-size", type=counting_number, metavar="N",
                        help="runs per Dask task (default: about 20 tasks per worker)")
    parser.add_argument("--out", type=Path, metavar="DIR",
                        help="output folder (default: results/<scenario>-<command>)")
    parser.add_argument("--progress", choices=PROGRESS_MODES, default="auto",
                        help="a bar on a terminal, plain lines otherwise (auto, the default), "
                             "or as chosen")
    parser.add_argument("--no-plots", action="store_true", help="do not draw the figures")


def _sweep(arguments):
    from .batch import sweep_specs
    from .master import parse_assignment

    fixed = dict(parse_assignment(text) for text in arguments.set)
    specs = sweep_specs(arguments.vary, fixed)
    return _run(arguments, "sweep", specs, {"vary": dict(arguments.vary)})


def _montecarlo(arguments):
    from .batch import MonteCarloRanges, montecarlo_specs
    from .master import parse_assignment
    from .scenario import load_scenario

    fixed = dict(parse_assignment(text) for text in arguments.set)
    ranges = MonteCarloRanges(attitude=arguments.attitude == "uniform", omega=arguments.omega,
                              tau=arguments.tau, inertia_error=arguments.inertia_error)
    scenario = load_scenario(arguments.scenario)
    specs = montecarlo_specs(scenario, arguments.runs, arguments.seed, ranges, fixed)
    return _run(arguments, "montecarlo", specs,
                {"runs": arguments.runs, "seed": arguments.seed, "attitude": arguments.attitude,
                 "omega": arguments.omega, "tau": arguments.tau,
                 "inertia_error": arguments.inertia_error}, scenario)


def _run(arguments, command, specs, described, scenario=None):
    from .batch import (STATUSES, RunOptions, run_batch, unmatched_law_targets, write_csv,
                        write_parquet)
    from .master import Master
    from .scenario import load_scenario

    scenario = scenario or load_scenario(arguments.scenario)
    check_experiment(scenario, arguments.step, arguments.stop)
    _resolve_engine(arguments, scenario)
    with Master(scenario, **master_arguments(arguments)) as master:
        fmi = master.fmi_version
        for warning in unmatched_law_targets(master, specs):
            print(f"warning: {warning}", file=sys.stderr)
    options = RunOptions(step_size=arguments.step, stop_time=arguments.stop,
                         ordering=arguments.ordering, record_interval=arguments.record_interval,
                         interface=arguments.interface, **interface_arguments(arguments),
                         **engine_arguments(arguments), **master_arguments(arguments))
    out = arguments.out or Path("results") / f"{scenario.name}-{command}"
    reporter = Progress(arguments.progress, f"{scenario.name} {command}", len(specs))
    try:
        batch = run_batch(scenario, specs, options, workers=arguments.workers,
                          scheduler=arguments.scheduler, progress=reporter.update,
                          chunk_size=arguments.chunk_size)
    finally:
        reporter.close()

    out.mkdir(parents=True, exist_ok=True)
    written = [write_csv(out / "runs.csv", batch)]
    parquet = write_parquet(out / "runs.parquet", batch)
    if parquet:
        written.append(parquet)
    counts = batch.counts()
    metadata = {
        "command": command, "scenario": scenario.name, **described,
        "set": arguments.set, "step": arguments.step, "stop": arguments.stop,
        "ordering": arguments.ordering, "record_interval": arguments.record_interval,
        "interface": arguments.interface, **interface_arguments(arguments),
        **engine_arguments(arguments), "fmi": fmi,
        "runs_planned": batch.runs, "runs_done": len(batch.rows), "counts": counts,
        "interrupted": batch.interrupted, "wall_time_s": round(batch.wall_time, 3),
        "workers": batch.workers, "scheduler": arguments.scheduler,
        "date": time.strftime("%Y-%m-%dT%H:%M:%S%z")}
    (out / "batch.json").write_text(json.dumps(metadata, indent=1) + "\n", encoding="utf-8")
    written.append(out / "batch.json")
    no_figures = None
    if arguments.no_plots:
        pass
    elif counts["ok"] == 0:
        no_figures = (f"no figures: no run completed ({counts['discard']} discard, "
                      f"{counts['error']} error); runs.csv gives each run's reason")
    else:
        from .batch_plots import plot_batch
        written += plot_batch(batch, out, title=f"{scenario.name} {command}")

    rate = len(batch.rows) / batch.wall_time if batch.wall_time > 0 else math.inf
    engine = f", engine {arguments.engine}" if arguments.interface == "co-simulation" else ""
    engine += f", FMI {fmi}"
    print(f"{scenario.name} {command}: {len(batch.rows)} of {batch.runs} runs "
          f"({', '.join(f'{counts[s]} {s}' for s in STATUSES)}) in {batch.wall_time:.2f} s "
          f"{batch.how}{engine} ({rate:.3g} runs/s)")
    if no_figures:
        print(no_figures)
    if batch.interrupted:
        print(f"interrupted: {batch.runs - len(batch.rows)} runs not done")
    for path in written:
        print(f"  wrote {path}")
    for column, unit in (("final_error_deg", "deg"), ("settling_time_s", "s"),
                         ("peak_torque_Nm", "N·m")):
        values = sorted(r[column] for r in batch.rows
                        if r["status"] == "ok" and r[column] is not None)
        if values:
            print(f"  {column:<18} ok runs: median {values[len(values) // 2]:.4g} {unit}, "
                  f"max {values[-1]:.4g} {unit} ({len(values)} runs)")
    return EXIT_INTERRUPTED if batch.interrupted else 0


class Progress:
    """Progress on stderr: tqdm with ETA on a terminal, plain lines otherwise."""

    def __init__(self, mode, description, total):
        if mode == "auto":
            mode = "bar" if sys.stderr.isatty() else "lines"
        self.mode, self.description, self.total = mode, description, total
        from .batch import STATUSES
        self.counts = dict.fromkeys(STATUSES, 0)
        self.started = time.perf_counter()
        self.last_line, self.last_done = self.started, 0
        self.first = None       # when the first run finished (the ETA leaves out the start-up)
        self.bar = None
        if mode == "bar":
            from tqdm import tqdm
            self.bar = tqdm(total=total, unit="run", desc=description, file=sys.stderr,
                            dynamic_ncols=True, smoothing=0.1)

    def update(self, done, total, row):
        self.counts[row["status"]] += 1
        if self.first is None:
            self.first = (time.perf_counter(), done)
        if self.bar is not None:
            self.bar.update(done - self.bar.n)
            if row["status"] != "ok":
                self.bar.set_postfix(discard=self.counts["discard"], error=self.counts["error"],
                                     refresh=False)
        elif self.mode == "lines":
            now = time.perf_counter()
            step = max(1, math.ceil(LINE_FRACTION * total))
            if (done == total or done - self.last_done >= step
                    or now - self.last_line >= LINE_INTERVAL):
                elapsed = now - self.started
                first_time, first_done = self.first
                eta = ("ETA --" if done == first_done else
                       f"ETA {(now - first_time) / (done - first_done) * (total - done):.0f} s")
                print(f"{self.description}: {done}/{total} runs "
                      f"({self.counts['discard']} discard, {self.counts['error']} error), "
                      f"{elapsed:.1f} s elapsed, {eta}", file=sys.stderr, flush=True)
                self.last_line, self.last_done = now, done

    def close(self):
        if self.bar is not None:
            self.bar.close()


def _vary(text):
    from .batch import parse_vary
    return parse_vary(text)


def _omega(text):
    return _optional_range(text, "--omega")


def _tau(text):
    interval = _optional_range(text, "--tau")
    if interval is not None and interval[0] <= 0:
        raise ValueError(f"--tau {text!r}: τ must be > 0.")
    return interval


def _optional_range(text, what):
    from .batch import parse_range
    return None if _is_none(text) else parse_range(text, what)


def _inertia_error(text):
    if _is_none(text):
        return None
    try:
        value = float(text)
    except ValueError:
        raise ValueError(f"--inertia-error {text!r}: expected a number or none.") from None
    if not (0.0 <= value < 1.0):
        raise ValueError(f"--inertia-error {text!r}: expected 0 <= E < 1.")
    return value


def _is_none(text):
    return str(text).strip().lower() == "none"
