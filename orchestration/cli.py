"""The command line: attitude-fmu (or python -m orchestration) list | run | compare."""

import argparse
import sys
import time
from pathlib import Path

from fmpy.util import write_csv
from tqdm import tqdm

from .batch_cli import add_batch_commands, add_interface_options, interface_arguments
from .compare import compare_files
from .loop_engine import LoopMaster
from .master import COUPLINGS, ENGINES, Master, SetupError, SimulationStopped, parse_assignment
from .model_exchange import ModelExchangeMaster
from .metrics import SETTLING_FRACTION, summarize
from .plots import plot_result
from .scenario import ORDERINGS, load_scenario, scenario_names

EXIT_FAILED = 1     # nothing written: bad arguments, parameters or FMUs, or a failed comparison
EXIT_STOPPED = 3    # an FMU stopped the run early; the result up to there is written


def main(argv=None):
    """Run the command line with `argv` (default sys.argv[1:]); returns the exit status."""
    parser = _parser()
    arguments = parser.parse_args(argv)
    try:
        return arguments.command(arguments)
    except (FileNotFoundError, ValueError, SetupError) as error:  # ParameterError is a ValueError
        print(f"error: {error}", file=sys.stderr)
        return EXIT_FAILED


def _parser():
    parser = argparse.ArgumentParser(
        prog="attitude-fmu",
        description="Co-simulate the SpacecraftPlant and AttitudeController FMUs "
                    "(Volosov & Shevchenko 2021) in the shipped SSP scenarios.")
    commands = parser.add_subparsers(title="commands", required=True, metavar="COMMAND")

    listing = commands.add_parser("list", help="list the scenarios",
                                  description="List the shipped scenarios with a one-line "
                                              "description each.")
    listing.set_defaults(command=_list)

    run = commands.add_parser(
        "run", help="run a scenario, write its CSV and figures",
        description="Run a scenario and write <OUT>/<scenario>.csv (FMPy's CSV conventions: "
                    "\"time\" in s, then one column per FMU output in SI units), its figures "
                    "(PNG) and print a summary.",
        epilog=f"Exit status: 0 when the run completes, {EXIT_STOPPED} when an FMU stops it "
               f"early (fmi2Discard or fmi2Error; the result up to there is written), "
               f"{EXIT_FAILED} when it cannot start.")
    run.add_argument("scenario", metavar="SCENARIO",
                     help="a scenario name (see 'list') or a folder holding SystemStructure.ssd")
    run.add_argument("--step", type=float, metavar="H",
                     help="communication step in s (default: the scenario's)")
    run.add_argument("--stop", type=float, metavar="T",
                     help="stop time in s (default: the scenario's)")
    run.add_argument("--set", action="append", default=[], metavar="COMPONENT.VARIABLE=VALUE",
                     help="override a parameter in SI units (radians), e.g. controller.tau=0.2 "
                          "or plant.referenceFrame=inertial; may be repeated")
    run.add_argument("--ordering", choices=ORDERINGS,
                     help="order of the exchange at each communication point (default: the "
                          "scenario's, gauss-seidel)")
    run.add_argument("--record-interval", type=int, metavar="N",
                     help="record every N-th communication point (default: the scenario's)")
    run.add_argument("--coupling", choices=COUPLINGS, default="hold",
                     help="how the torque is applied over a communication step: held at its "
                          "value at t_k (hold, the default), interpolated with the controller's "
                          "derivative dM_c/dt (derivatives, an O(H^2) error) or with the slope of "
                          "the last two points (extrapolate)")
    run.add_argument("--engine", choices=ENGINES, default="master",
                     help="who runs the plant-controller pair: the two FMUs under the fmpy master "
                          "(master, the default) or the AttitudeLoop FMU, which makes the same "
                          "exchange in C (loop; Gauss-Seidel only, the same results)")
    run.add_argument("--tolerance", type=float, metavar="RTOL",
                     help="relative tolerance for the FMUs' fmi2SetupExperiment: the plant then integrates "
                          "each step with error-controlled Dormand-Prince 5(4) steps to it (default: "
                          "none, fixed RK4 steps of internalStep)")
    run.add_argument("--out", type=Path, default=Path("results"), metavar="DIR",
                     help="folder for the CSV and the figures (default: results)")
    add_interface_options(run)
    run.set_defaults(command=_run)

    compare = commands.add_parser(
        "compare", help="compare a result CSV with a reference CSV",
        description="Interpolate RESULT onto the times of REFERENCE and check every signal "
                    "(or only --columns) against |result - reference| <= atol + rtol*|reference|. "
                    "Names each signal that leaves its tolerance with its worst time and value.",
        epilog=f"Exit status: 0 when every signal is within its tolerance, {EXIT_FAILED} "
               "otherwise.")
    compare.add_argument("result", type=Path, metavar="RESULT.csv")
    compare.add_argument("reference", type=Path, metavar="REFERENCE.csv")
    compare.add_argument("--rtol", type=float, default=1e-6,
                         help="relative tolerance (default 1e-6)")
    compare.add_argument("--atol", type=float, default=1e-9,
                         help="absolute tolerance (default 1e-9)")
    compare.add_argument("--columns", nargs="+", metavar="NAME",
                         help="the signals to compare (default: every signal of the reference)")
    compare.set_defaults(command=_compare)
    add_batch_commands(commands)
    return parser


def _list(arguments):
    names = scenario_names()
    width = max(map(len, names))
    for name in names:
        print(f"{name:<{width}}  {load_scenario(name).description}")
    return 0


def _run(arguments):
    overrides = dict(parse_assignment(text) for text in arguments.set)
    scenario = load_scenario(arguments.scenario)
    master_class = (ModelExchangeMaster if arguments.interface == "model-exchange" else
                    LoopMaster if arguments.engine == "loop" else Master)
    with master_class(scenario) as master:
        bar = tqdm(unit="step", disable=not sys.stderr.isatty(), leave=False, desc=scenario.name)

        def progress(done, total):
            bar.total = total
            bar.update(done - bar.n)

        started = time.perf_counter()
        stop = None
        try:
            result = master.run(step_size=arguments.step, stop_time=arguments.stop,
                                parameters=overrides, ordering=arguments.ordering,
                                record_interval=arguments.record_interval, progress=progress,
                                **interface_arguments(arguments))
        except SimulationStopped as stopped:
            result, stop = stopped.result, stopped
        finally:
            bar.close()
        elapsed = time.perf_counter() - started

    for message in result.messages:
        print(message, file=sys.stderr)
    for note in result.notes:
        print(f"note: {note}", file=sys.stderr)
    arguments.out.mkdir(parents=True, exist_ok=True)
    csv = arguments.out / f"{scenario.name}.csv"
    write_csv(csv, result.values)
    coupling = (f", coupling {result.coupling}, engine {result.engine}" if result.interface == "co-simulation"
                else "")
    print(f"{scenario.name}: {len(result.values)} rows, H = {result.step_size:g} s, "
          f"{result.ordering}{coupling}, in {elapsed:.2f} s of wall time")
    if stop is not None:
        print(f"stopped early: {stop.reason}")
    if len(result.values) == 0:
        return EXIT_STOPPED
    for path in [csv] + plot_result(result, arguments.out):
        print(f"  wrote {path}")
    summary = summarize(result.values)
    settling = ("not settled" if summary.settling_time is None
                else f"{summary.settling_time:.6g} s")
    print(f"  final time               {summary.final_time:.6g} s\n"
          f"  final attitude error     {summary.final_error:.6g} deg "
          f"(initial {summary.initial_error:.6g} deg)\n"
          f"  peak |M_c|               {summary.peak_torque:.6g} N·m\n"
          f"  settling time ({SETTLING_FRACTION:.0%} band, {summary.settling_threshold:.3g} deg)"
          f"  {settling}")
    return 0 if stop is None else EXIT_STOPPED


def _compare(arguments):
    names, deviations = compare_files(arguments.result, arguments.reference,
                                      arguments.rtol, arguments.atol, arguments.columns)
    for deviation in deviations:
        print(deviation)
    print(f"{len(names) - len(deviations)} of {len(names)} signals within rtol = "
          f"{arguments.rtol:g}, atol = {arguments.atol:g}")
    return EXIT_FAILED if deviations else 0
