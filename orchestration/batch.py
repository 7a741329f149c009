"""Batch runs of a scenario: parameter sweeps and Monte Carlo, serially or on Dask.

A batch is a list of RunSpec (an index, the parameter overrides of that run, for a Monte
Carlo run its seed) and the run options shared by every run (step, stop time, ordering,
record interval). Every run gives one row (see row_columns): its parameters, its status —
"ok", "discard" (an FMU returned fmi2Discard, e.g. a singular attitude) or "error"
(fmi2Error, a parameter the FMU or the master refuses, any other failure) — with the reason
and the FMUs' messages, and the metrics of its result. A run that fails is recorded, never
dropped; rows are sorted by run index, and the same specs give the same rows whatever the
number of workers or the chunking.

FMU reuse. The runs of a batch in this process, or on one worker thread, go to one
orchestration.master.Master of the scenario, which keeps its FMU instances and resets them
with fmi2Reset between runs: the result of a run is the same to the bit as that of new
instances (tests/test_batch.py checks that). bench/bench_reset.py measures what that
saves. Session is that Master's name here.

Parallel runs. run_batch(..., workers=N) starts a dask.distributed LocalCluster of N
worker processes with one thread each (N defaults to the number of cores) and stops it at
the end; scheduler="tcp://HOST:PORT" uses an existing cluster as it is. The FMU files and
the scenario travel with the tasks (the workers need this package and fmpy, not the FMUs
or the scenario folder); each worker process keeps one Master per scenario and thread.
workers=0 runs in this process without Dask. The default, workers=None, times the first
run in this process and goes on serially when the whole batch would take less than
SERIAL_BELOW_S (a local cluster costs more than it saves below that: bench/bench_startup.py
measures the break-even), else starts the cluster for the other runs; BatchResult.how
says which and why. The worker processes are spawned, so a script that starts a
LocalCluster through run_batch needs the `if __name__ == "__main__":` guard.

Metrics of a run (of its recorded points, so of every record_interval-th communication
point and the last one; use record_interval=1 for every point):
  final_time_s             the last communication point reached (s)
  initial_error_deg, final_error_deg
                           the attitude error (orchestration.metrics) at the first and the
                           last recorded point (deg)
  peak_torque_Nm           max |M_c| (N·m)
  settling_time_s          metrics.summarize's settling time (2 % band of the initial
                           error); empty when the error does not settle or the run did
                           not complete
  lyapunov_rate_residual_per_s
                           max |V̇_c/V_c + 1/τ| (1/s) over the recorded points, where V̇_c/V_c
                           is taken as ln(V_c(t_{i+1})/V_c(t_i))/(t_{i+1} − t_i) between
                           consecutive points with V_c above 1e-16·max V_c (below, V_c is
                           rounding noise). Only for the full law (feedforward = true) of
                           the angles, Rodrigues or MRP, for which V̇_c = −V_c/τ once
                           ω = ω_C (docs/MODEL.md); empty otherwise. The start, where the
                           dynamic loop has not yet brought ω to ω_C, dominates it.

Monte Carlo draws (montecarlo_specs). Run i of seed S draws each quantity from its own
stream numpy.random.default_rng([S, i, k]) (k = 0 attitude, 1 rate, 2 τ, 3 inertia), so a
run does not depend on how many runs there are nor on which other quantities are drawn:
  attitude   uniform on SO(3) (scipy Rotation.random), relative to the reference frame,
             mapped to the plant's start set: Lambda_start (λ0 ≥ 0), Phi_start (from S as
             the plant does), q_start = λ/λ0, sigma_start = λ/(1 + λ0)
  rates      omega_start[i] uniform in [lo, hi] rad/s, each axis, default [−0.01, 0.01]
  τ          controller.tau uniform in [lo, hi] s; default: the scenario's, not drawn
  inertia    controller.J[i,j] = J[i,j]·(1 + ε_ij), ε_ij = ε_ji uniform in [−e, e] (the
             controller's model of the plant's J; symmetric), default e = 0.1
"""

import atexit
import csv
import hashlib
import math
import os
import signal
import tempfile
import threading
import time as _time
import uuid
from dataclasses import dataclass, field, replace
from itertools import product
from pathlib import Path

import numpy as np
from fmpy.fmi2 import fmi2Discard

from .interfaces import COUPLINGS, DEFAULT_RTOL, ENGINES, INTERFACES
from .loop_engine import LoopMaster
from .master import (Master, ParameterError, SetupError, SimulationStopped, convert, settable_variable,
                     split_name)
from .metrics import rotation_angle, summarize
from .model_exchange import ModelExchangeMaster
from .scenario import ORDERINGS, load_scenario

STATUSES = ("ok", "discard", "error")

METRIC_COLUMNS = ("final_time_s", "initial_error_deg", "final_error_deg", "peak_torque_Nm",
                  "settling_time_s", "lyapunov_rate_residual_per_s")

CHUNKS_PER_THREAD = 20      # default Dask tasks per worker thread of a batch

# A batch whose serial run time (estimated from its first run) is below this runs
# serially by default. A 2-worker LocalCluster on a 2-core machine costs S = 2.5-8 s to
# start and stop (more under load) and then runs 1.5x faster, so it pays off above
# S / (1 - 1/1.5) = 7-25 s of serial work (issue 16's 20 runs: 3.1 s serial, 6.2 s on the
# cluster, S = 4.2 s: 12 s). bench/bench_startup.py measures the break-even.
SERIAL_BELOW_S = 10.0

LAW_TARGETS = {1: "Phi_target", 2: "Lambda_target", 3: "q_target", 4: "sigma_target"}

LYAPUNOV_FLOOR = 1e-16      # V_c below this fraction of its maximum is not used
LYAPUNOV_LAWS = (1, 3, 4)   # EulerKrylov312, Rodrigues, ModifiedRodrigues

ATTITUDE_STARTS = {1: "Phi_start", 2: "Lambda_start", 3: "q_start", 4: "sigma_start"}


# ------------------------------------------------------------------------------------------
# What a batch runs
# ------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class RunSpec:
    """One run of a batch.

    index: its place in the batch (rows are sorted by it); parameters: overrides
    {"component.variable": value} on top of the scenario's (SI units); seed: the Monte Carlo
    seed, None for a sweep; factors: named scalars that describe the run for the table and
    the plots (a sweep: the varied values; a Monte Carlo: the drawn quantities summarised).
    """
    index: int
    parameters: dict
    seed: int | None = None
    factors: dict = field(default_factory=dict)


@dataclass
class RunOptions:
    """Options shared by every run of a batch; None: the scenario's (solver and rtol: those
    of model_exchange). interface: "co-simulation" or "model-exchange"."""
    step_size: float | None = None
    stop_time: float | None = None
    ordering: str | None = None
    record_interval: int | None = None
    interface: str = "co-simulation"
    solver: str | None = None
    rtol: float | None = None
    coupling: str | None = None     # co-simulation: one of interfaces.COUPLINGS; None: hold
    tolerance: float | None = None  # co-simulation: the FMUs' relative tolerance; None: none
    engine: str = "master"          # co-simulation: one of interfaces.ENGINES
    fmi: int | None = None          # the edition of the project's FMUs (Master's fmi)

    def as_dict(self):
        """The keyword arguments of the master's run()."""
        options = {"step_size": self.step_size, "stop_time": self.stop_time,
                   "ordering": self.ordering, "record_interval": self.record_interval}
        if self.interface == "model-exchange":
            options.update({"solver": self.solver or "cvode", "rtol": self.rtol or DEFAULT_RTOL})
        else:
            options.update({"coupling": self.coupling, "tolerance": self.tolerance})
        return options

    def master(self, scenario):
        """A master of `scenario` for the interface and the engine."""
        if self.interface not in INTERFACES:
            raise ValueError(f"interface {self.interface!r} is not one of {', '.join(INTERFACES)}.")
        if self.engine not in ENGINES:
            raise ValueError(f"engine {self.engine!r} is not one of {', '.join(ENGINES)}.")
        if self.interface == "model-exchange":
            return ModelExchangeMaster(scenario, fmi=self.fmi)
        return (LoopMaster if self.engine == "loop" else Master)(scenario, fmi=self.fmi)


@dataclass
class BatchResult:
    """The rows of a batch (sorted by run index) and how it went.

    rows: one dict per finished run, keys among columns; parameter_columns: the parameter
    and factor columns (what the plots scatter against); interrupted: stopped by Ctrl-C,
    rows then holds only the finished runs; wall_time (s); workers: the worker count (0:
    serial in this process); how: where the runs went and, when chosen by default, why.
    """
    scenario: str
    rows: list
    columns: list
    parameter_columns: list
    factor_columns: list
    runs: int
    interrupted: bool
    wall_time: float
    workers: int
    how: str = ""

    def counts(self):
        """{status: number of rows}."""
        counts = dict.fromkeys(STATUSES, 0)
        for row in self.rows:
            counts[row["status"]] += 1
        return counts


def parse_range(text, what="range"):
    """'lo:hi' -> (lo, hi) floats with lo <= hi."""
    parts = str(text).split(":")
    try:
        lo, hi = (float(p) for p in parts)
    except ValueError:
        raise ValueError(f"{what} {text!r}: expected LO:HI, two numbers.") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and lo <= hi):
        raise ValueError(f"{what} {text!r}: expected finite LO <= HI.")
    return lo, hi


def parse_vary(text):
    """'component.variable=start:stop:count' -> (name, [count values evenly spaced from
    start to stop]); 'component.variable=a,b,c' -> (name, ['a', 'b', 'c']) (any literals,
    e.g. enumeration items)."""
    name, equals, values = str(text).partition("=")
    name, values = name.strip(), values.strip()
    if not equals or "." not in name or not values:
        raise ValueError(f"--vary {text!r}: expected COMPONENT.VARIABLE=START:STOP:COUNT "
                         "(or =A,B,C), e.g. controller.tau=0.2:2:10.")
    if ":" in values:
        parts = values.split(":")
        try:
            if len(parts) != 3:
                raise ValueError
            start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
        except ValueError:
            raise ValueError(f"--vary {text!r}: expected START:STOP:COUNT with a whole "
                             "COUNT.") from None
        if count < 1 or not (math.isfinite(start) and math.isfinite(stop)):
            raise ValueError(f"--vary {text!r}: COUNT must be at least 1, START and STOP "
                             "finite.")
        return name, [float(v) for v in np.linspace(start, stop, count)]
    items = [v.strip() for v in values.split(",") if v.strip()]
    for item in items:
        if not (_is_number(item) or item.isidentifier()):
            raise ValueError(f"--vary {text!r}: {item!r} is neither a number nor a name; a "
                             "range is START:STOP:COUNT, e.g. controller.tau=0.2:2:10.")
    return name, items


def _is_number(text):
    try:
        float(text)
    except ValueError:
        return False
    return True


def sweep_specs(vary, fixed=None):
    """The grid of a sweep: vary is [(name, values)] (or a dict); the runs take every
    combination, the last name varying fastest. fixed: overrides of every run."""
    items = list(vary.items()) if isinstance(vary, dict) else list(vary)
    names = [name for name, _ in items]
    if len(set(names)) != len(names):
        raise ValueError(f"A parameter is varied twice: {', '.join(names)}.")
    for name in names:
        if name in (fixed or {}):
            raise ValueError(f"{name} is both varied and set.")
    specs = []
    for index, values in enumerate(product(*(values for _, values in items))):
        chosen = dict(zip(names, values))
        specs.append(RunSpec(index=index, parameters={**(fixed or {}), **chosen},
                             factors=dict(chosen)))
    return specs


@dataclass
class MonteCarloRanges:
    """The distributions of a Monte Carlo (see the module's docstring); None: not drawn."""
    attitude: bool = True                       # uniform on SO(3)
    omega: tuple | None = (-0.01, 0.01)         # rad/s, each axis
    tau: tuple | None = None                    # s
    inertia_error: float | None = 0.1           # relative, each element of J


IDENTITY_QUATERNION = np.array([[1.0, 0.0, 0.0, 0.0]])


def uniform_quaternion(rng):
    """A unit quaternion (scalar first, λ0 >= 0) uniform on SO(3)."""
    from scipy.spatial.transform import Rotation
    x, y, z, w = Rotation.random(random_state=rng).as_quat()   # scipy: scalar last
    quaternion = np.array([w, x, y, z])
    return -quaternion if quaternion[0] < 0 else quaternion


def dcm_from_quaternion(quaternion):
    """S (14) of a unit quaternion Λ = (λ0, λ): X_body = S X_ref."""
    scalar, (x, y, z) = quaternion[0], quaternion[1:]
    cross = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    return np.eye(3) - 2.0 * scalar * cross + 2.0 * cross @ cross


def attitude_start(quaternion, parameterization):
    """The plant's start parameters {name: value} for the attitude `quaternion` (scalar
    first) in the set `parameterization` (1 angles, 2 quaternion, 3 Rodrigues, 4 MRP),
    converted as docs/MODEL.md converts the plant's outputs."""
    q = np.asarray(quaternion, dtype=float)
    if q[0] < 0:
        q = -q
    if parameterization == 1:
        s = dcm_from_quaternion(q)
        values = [math.asin(min(1.0, max(-1.0, s[1, 2]))), math.atan2(-s[0, 2], s[2, 2]),
                  math.atan2(-s[1, 0], s[1, 1])]
    elif parameterization == 2:
        values = list(q)
    elif parameterization == 3:
        values = list(q[1:] / q[0]) if q[0] > 0 else [math.inf] * 3
    elif parameterization == 4:
        values = list(q[1:] / (1.0 + q[0]))
    else:
        raise ValueError(f"parameterization {parameterization!r} is not 1..4")
    name = ATTITUDE_STARTS[parameterization]
    return {f"plant.{name}[{i}]": float(v) for i, v in enumerate(values, start=1)}


def montecarlo_specs(scenario, runs, seed, ranges=None, fixed=None):
    """The runs of a Monte Carlo of `scenario` (a Scenario, a name or a folder): `runs`
    runs of seed `seed` drawn from `ranges` (a MonteCarloRanges) on top of the overrides
    `fixed`. See the module's docstring for the distributions."""
    ranges = ranges or MonteCarloRanges()
    fixed = dict(fixed or {})
    if runs < 1:
        raise ValueError(f"--runs must be at least 1, not {runs}.")
    if not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"The seed must be a whole number >= 0, not {seed!r}.")
    scenario = _scenario_of(scenario)
    with Master(scenario) as master:
        parameterization = _resolved(master, fixed, "plant", "parameterization")
        inertia = {f"J[{i},{j}]": _resolved(master, fixed, "controller", f"J[{i},{j}]")
                   for i in (1, 2, 3) for j in (1, 2, 3)}
    drawn_names = []
    if ranges.attitude:
        drawn_names += [f"plant.{ATTITUDE_STARTS[parameterization]}[{i}]"
                        for i in range(1, 5 if parameterization == 2 else 4)]
    if ranges.omega is not None:
        drawn_names += [f"plant.omega_start[{i}]" for i in (1, 2, 3)]
    if ranges.tau is not None:
        drawn_names.append("controller.tau")
    if ranges.inertia_error is not None:
        drawn_names += [f"controller.{name}" for name in inertia]
    clash = [name for name in drawn_names if name in fixed]
    if clash:
        raise ValueError(f"Drawn by the Monte Carlo and also set: {', '.join(clash)}.")

    specs = []
    for index in range(runs):
        def stream(k):
            return np.random.default_rng([int(seed), index, k])
        parameters, factors = dict(fixed), {}
        if ranges.attitude:
            quaternion = uniform_quaternion(stream(0))
            parameters.update(attitude_start(quaternion, parameterization))
            factors["start_rotation_deg"] = float(rotation_angle(IDENTITY_QUATERNION, quaternion[None, :])[0])
        if ranges.omega is not None:
            omega = stream(1).uniform(ranges.omega[0], ranges.omega[1], 3)
            parameters.update({f"plant.omega_start[{i}]": float(w)
                               for i, w in enumerate(omega, start=1)})
            factors["omega_start_norm"] = float(np.linalg.norm(omega))
        if ranges.tau is not None:
            tau = float(stream(2).uniform(ranges.tau[0], ranges.tau[1]))
            parameters["controller.tau"] = tau
            factors["controller.tau"] = tau
        if ranges.inertia_error is not None:
            e = ranges.inertia_error
            upper = stream(3).uniform(-e, e, 6)
            epsilon = np.zeros((3, 3))
            epsilon[np.triu_indices(3)] = upper
            epsilon = np.triu(epsilon) + np.triu(epsilon, 1).T
            J = np.array([[inertia[f"J[{i},{j}]"] for j in (1, 2, 3)] for i in (1, 2, 3)])
            model = J * (1.0 + epsilon)
            parameters.update({f"controller.J[{i},{j}]": float(model[i - 1, j - 1])
                               for i in (1, 2, 3) for j in (1, 2, 3)})
            factors["J_relative_error"] = float(np.linalg.norm(model - J) / np.linalg.norm(J))
        specs.append(RunSpec(index=index, parameters=parameters, seed=int(seed),
                             factors=factors))
    return specs


def _resolved(master, overrides, component, variable):
    """The value of component.variable for a run: the override, else the scenario's, else
    the FMU's start value, converted to the variable's type."""
    qualified = f"{component}.{variable}"
    model = master.models[component]
    if qualified in overrides:
        value = overrides[qualified]
    elif variable in master.scenario.component(component).parameters:
        value = master.scenario.component(component).parameters[variable].value
    else:
        value = model.variables[variable].start
    return convert(model, component, variable, value)


def unmatched_law_targets(master, specs):
    """Warnings, one per law, about runs whose controller.law reads a target that neither
    the scenario nor the run sets (so it is the FMU's default, no rotation), while the
    scenario's target is that of another law: e.g. a sweep over controller.law of a
    scenario written for EulerKrylov312 with its Phi_target. Runs that track the program
    (controller.program = true, Φ_S(t) in any law) read no constant target."""
    controller = master.scenario.component("controller").parameters
    given = {f"controller.{name}" for name in controller}
    warned = {}
    for spec in specs:
        if _resolved(master, spec.parameters, "controller", "program"):
            continue
        law = _resolved(master, spec.parameters, "controller", "law")
        target = LAW_TARGETS[law]
        named = given | set(spec.parameters)
        if any(n.startswith(f"controller.{target}[") for n in named):
            continue
        others = sorted({LAW_TARGETS[x] for x in LAW_TARGETS
                         if x != law and any(n.startswith(f"controller.{LAW_TARGETS[x]}[")
                                             for n in named)})
        if others and law not in warned:
            items = master.models["controller"].variables["law"].declaredType.items
            item = next(i.name for i in items if int(i.value) == law)
            warned[law] = (f"controller.law = {item}: its target controller.{target} is set "
                           f"neither by the scenario nor by --set, so those runs aim at the "
                           f"default (no rotation), not at the scenario's "
                           f"{', '.join(others)}; set it, e.g. --set controller.{target}[1]=...")
    return list(warned.values())


def check_names(master, names):
    """ParameterError unless every "component.variable" of `names` is a settable variable
    of the scenario's FMUs (the values are checked run by run)."""
    for qualified in names:
        component, variable = split_name(qualified, master.models)
        settable_variable(master.models[component], component, variable)


# A scenario's FMUs instantiated once and run any number of times, as every Master keeps
# them (orchestration.master): the name batch runs have given it.
Session = Master


# ------------------------------------------------------------------------------------------
# One run -> one row
# ------------------------------------------------------------------------------------------

def run_row(session, spec, options=None):
    """Run `spec` in `session` (a Master) with `options` (a RunOptions) and return its row."""
    options = options or RunOptions()
    row = {"run": spec.index, "seed": spec.seed, **spec.parameters, **spec.factors}
    result, status, reason = None, "ok", ""
    try:
        result = session.run(parameters=spec.parameters, **options.as_dict())
    except SimulationStopped as stopped:
        result = stopped.result
        status = "discard" if stopped.status == fmi2Discard else "error"
        reason = stopped.reason
    except (ParameterError, SetupError, ValueError) as error:
        status, reason = "error", str(error).split("; its log:")[0]
    except Exception as error:     # anything else is this run's failure, not the batch's
        status, reason = "error", f"{type(error).__name__}: {error}"
    messages = result.messages if result is not None else session.last_messages
    row.update(status=status, reason=reason)
    row.update(run_metrics(result, status))
    row["messages"] = " | ".join(str(m) for m in messages)
    return row


def run_metrics(result, status="ok"):
    """The metric columns (METRIC_COLUMNS) of a Result (None: all empty)."""
    metrics = dict.fromkeys(METRIC_COLUMNS)
    if result is None or len(result.values) == 0:
        return metrics
    values = result.values
    summary = summarize(values)
    metrics.update(
        final_time_s=summary.final_time,
        initial_error_deg=summary.initial_error,
        final_error_deg=summary.final_error,
        peak_torque_Nm=summary.peak_torque,
        settling_time_s=summary.settling_time if status == "ok" else None,
        lyapunov_rate_residual_per_s=lyapunov_rate_residual(values, result.parameters))
    return metrics


def lyapunov_rate_residual(values, parameters):
    """max |V̇_c/V_c + 1/τ| (1/s) of a result (see the module's docstring), or None where
    the law gives no exponential decay or too few points are usable."""
    law = parameters.get("controller.law")
    if law not in LYAPUNOV_LAWS or not parameters.get("controller.feedforward"):
        return None
    tau = float(parameters["controller.tau"])
    v, t = values["V_c"], values["time"]
    if len(v) < 2 or not np.all(np.isfinite(v)) or v.max() <= 0.0:
        return None
    usable = v > LYAPUNOV_FLOOR * v.max()
    pairs = usable[:-1] & usable[1:] & (np.diff(t) > 0)
    if not pairs.any():
        return None
    rate = np.log(v[1:][pairs] / v[:-1][pairs]) / np.diff(t)[pairs]
    return float(np.max(np.abs(rate + 1.0 / tau)))


# ------------------------------------------------------------------------------------------
# Running a batch
# ------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class _Payload:
    """What a worker needs for a scenario: the scenario and its FMU files' bytes."""
    scenario: object
    fmus: tuple         # ((component, file name, bytes), ...)
    key: str


def _payload(master):
    fmus = tuple((name, model.path.name, model.path.read_bytes())
                 for name, model in master.models.items())
    digest = hashlib.sha256()
    for name, filename, data in fmus:
        digest.update(name.encode() + b"\0" + filename.encode() + b"\0" + data)
    digest.update(repr(master.scenario).encode())
    return _Payload(scenario=master.scenario, fmus=fmus, key=digest.hexdigest()[:20])


class _Kept:
    """A worker's Master (its session) with the lock its task holds while it runs, so that
    close_sessions (run on the worker's event loop, possibly while a cancelled task still
    runs) never closes a Master in use: it leaves that one to the task."""

    def __init__(self, session):
        self.session = session
        self.lock = threading.Lock()
        self.closing = False
        self.closed = False

    def close(self):
        if not self.closed:
            self.closed = True
            try:
                self.session.close()
            except Exception:
                pass


_SESSIONS = {}      # (payload key, thread id) -> _Kept
_SESSIONS_LOCK = threading.Lock()


def _kept_session(payload, options):
    """This process's (and thread's) master of the payload's scenario for the interface of
    `options`, made once from the FMU files written to a folder named after their hash."""
    key = (payload.key, options.interface, threading.get_ident())
    with _SESSIONS_LOCK:
        kept = _SESSIONS.get(key)
    if kept is None:
        folder = Path(tempfile.gettempdir()) / f"attitude-fmu-batch-{payload.key}"
        folder.mkdir(exist_ok=True)
        sources = {}
        for component, filename, data in payload.fmus:
            path = folder / f"{component}-{filename}"
            if not path.is_file() or path.stat().st_size != len(data):
                partial = path.with_suffix(f".{os.getpid()}.part")
                partial.write_bytes(data)
                os.replace(partial, path)
            sources[component] = str(path)
        scenario = replace(payload.scenario, components=[
            replace(c, source=sources[c.name]) for c in payload.scenario.components])
        kept = _Kept(options.master(scenario))
        with _SESSIONS_LOCK:
            if not _SESSIONS:
                atexit.register(close_sessions)
            _SESSIONS[key] = kept
    return kept


def close_sessions():
    """Close every Master kept by this process (called on the workers at the end of a
    batch, so that a cluster is left as it was found, and at exit). A Master that a task
    is still running is closed by that task when it ends. Returns how many were kept."""
    with _SESSIONS_LOCK:
        kept = list(_SESSIONS.values())
        _SESSIONS.clear()
    for k in kept:
        if k.lock.acquire(blocking=False):
            try:
                k.close()
            finally:
                k.lock.release()
        else:
            k.closing = True
    return len(kept)


def _run_chunk(payload, specs, options):
    """A Dask task: the rows of `specs`."""
    while True:
        kept = _kept_session(payload, options)
        with kept.lock:
            if kept.closed:         # closed between the look-up and the lock: a new one
                continue
            try:
                return [run_row(kept.session, spec, options) for spec in specs]
            finally:
                if kept.closing:
                    kept.close()


def dask_setup(worker):
    """Dask's preload hook, for the workers of our own LocalCluster (preload=
    ["orchestration.batch"]): Ctrl-C is the client's to handle (see _run_on_dask)."""
    try:
        signal.signal(signal.SIGINT, signal.SIG_IGN)
    except ValueError:      # not the main thread
        pass


def default_workers():
    """The number of cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


def run_batch(scenario, specs, options=None, workers=None, scheduler=None, progress=None,
              chunk_size=None):
    """Run `specs` (RunSpecs) of `scenario` and return a BatchResult.

    options: a RunOptions; workers: the LocalCluster's worker processes (0: serially in
    this process, no Dask; None, the default: serially when the batch is short, see
    SERIAL_BELOW_S, else one per core); scheduler: "tcp://HOST:PORT" of an existing Dask
    cluster, used as it is (workers is then ignored; SchedulerUnreachable when it cannot be
    reached within Dask's connect timeout); progress: called as
    progress(rows done, runs, row) after each run (on Dask: as each task's rows come back);
    chunk_size: runs per Dask task (default: as many as make about CHUNKS_PER_THREAD tasks
    per worker thread, which keeps Dask's per-task cost, a few ms, small against the runs
    while the tasks still balance the load and report progress). A parameter name that no
    FMU has raises ParameterError before any run; Ctrl-C (KeyboardInterrupt) ends the batch
    and keeps the finished rows (interrupted).
    """
    options = options or RunOptions()
    specs = sorted(specs, key=lambda s: s.index)
    if len({s.index for s in specs}) != len(specs):
        raise ValueError("Two runs of the batch have the same index.")
    if options.ordering is not None and options.ordering not in ORDERINGS:
        raise ValueError(f"ordering {options.ordering!r} is not one of {', '.join(ORDERINGS)}.")
    if options.coupling is not None and options.coupling not in COUPLINGS:
        raise ValueError(f"coupling {options.coupling!r} is not one of {', '.join(COUPLINGS)}.")
    scenario = _scenario_of(scenario)
    started = _time.perf_counter()
    rows, interrupted = [], False
    parameter_names = list(dict.fromkeys(n for s in specs for n in s.parameters))
    factor_names = list(dict.fromkeys(n for s in specs for n in s.factors))

    def done(row):
        rows.append(row)
        if progress is not None:
            progress(len(rows), len(specs), row)

    serial = scheduler is None and workers in (0, None)
    how, n_workers, remaining = "serially (workers = 0)", 0, specs
    with options.master(scenario) as master:
        check_names(master, parameter_names)
        if options.interface == "co-simulation":
            master.check_coupling(options.coupling or "hold")
        try:
            if serial and workers is None and specs:
                first = _time.perf_counter()
                done(run_row(master, specs[0], options))
                estimate = (_time.perf_counter() - first) * len(specs)
                remaining = specs[1:]
                serial = estimate < SERIAL_BELOW_S
                if serial:
                    how = (f"serially: about {estimate:.2g} s of runs, below the "
                           f"{SERIAL_BELOW_S:g} s from which a local Dask cluster pays for "
                           "its start (--workers N starts one)")
            if serial:
                for spec in remaining:
                    done(run_row(master, spec, options))
        except KeyboardInterrupt:
            interrupted = True
        payload = None if serial or interrupted else _payload(master)
    if payload is not None:
        interrupted, n_workers = _run_on_dask(payload, remaining, options, workers, scheduler,
                                              chunk_size, done)
        how = (f"on the Dask cluster at {scheduler}" if scheduler else
               f"on a local Dask cluster of {n_workers} worker{'s' * (n_workers != 1)}")
    rows.sort(key=lambda r: r["run"])
    return BatchResult(
        scenario=scenario.name, rows=rows, columns=row_columns(parameter_names, factor_names),
        parameter_columns=parameter_names, factor_columns=factor_names, runs=len(specs),
        interrupted=interrupted, wall_time=_time.perf_counter() - started, workers=n_workers,
        how=how)


def _run_on_dask(payload, specs, options, workers, scheduler, chunk_size, done):
    import logging

    from distributed import Client, LocalCluster, as_completed

    cluster = None
    if scheduler is None:
        workers = default_workers() if workers is None else int(workers)
        if workers < 1:
            raise ValueError(f"workers must be at least 1 (0: serially), not {workers}.")
        # Ctrl-C, which a terminal sends to the whole process group, is the client's to
        # handle: the worker processes are spawned with it ignored (a disposition that
        # survives exec), and dask_setup ignores it in any worker restarted later. So a
        # Ctrl-C during the few seconds the cluster takes to start is ignored too.
        previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
        try:
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                   dashboard_address=":0", silence_logs=logging.ERROR,
                                   preload=[__name__])
        finally:
            signal.signal(signal.SIGINT, previous)
        client = Client(cluster)
    else:
        client = _connect(Client, scheduler)
    interrupted = False
    futures = []
    try:
        threads = client.nthreads()
        n_workers = len(threads)
        if chunk_size is None:      # about CHUNKS_PER_THREAD tasks per worker thread
            tasks = CHUNKS_PER_THREAD * max(1, sum(threads.values()))
            chunk_size = math.ceil(len(specs) / tasks)
        chunk_size = max(1, int(chunk_size))
        shared = client.scatter(payload, broadcast=True)
        chunks = [specs[i:i + chunk_size] for i in range(0, len(specs), chunk_size)]
        batch = uuid.uuid4().hex[:12]
        futures = [client.submit(_run_chunk, shared, chunk, options, pure=False,
                                 key=f"attitude-batch-{batch}-{chunk[0].index}")
                   for chunk in chunks]
        try:
            for future in as_completed(futures):
                for row in future.result():
                    done(row)
        except KeyboardInterrupt:
            interrupted = True
    finally:
        try:
            if futures:
                client.cancel(futures)
            try:
                client.run(close_sessions)
            except Exception:
                pass
            client.close()
            if cluster is not None:
                cluster.close()
        except KeyboardInterrupt:
            interrupted = True
    return interrupted, n_workers


class SchedulerUnreachable(ConnectionError):
    """The Dask scheduler given to run_batch does not answer."""


def _connect(Client, address):
    """A Client of the scheduler at `address`; SchedulerUnreachable, in one line naming the
    address and Dask's connect timeout, when it cannot be reached."""
    import dask

    timeout = dask.config.get("distributed.comm.timeouts.connect")
    try:
        return Client(address, timeout=timeout)
    except (OSError, TimeoutError) as error:
        raise SchedulerUnreachable(
            f"--scheduler {address}: no Dask scheduler answered within {timeout} (Dask's "
            "distributed.comm.timeouts.connect, e.g. DASK_DISTRIBUTED__COMM__TIMEOUTS__CONNECT"
            f"=30s): {type(error).__name__}") from None
    except ValueError as error:     # not an address Dask understands
        raise SchedulerUnreachable(f"--scheduler {address}: {error}") from None


def row_columns(parameter_names, factor_names):
    """The columns of the rows, in order."""
    factors = [n for n in factor_names if n not in parameter_names]
    return (["run", "seed", "status", "reason"] + list(parameter_names) + factors
            + list(METRIC_COLUMNS) + ["messages"])


def sweep(scenario, vary, fixed=None, options=None, **batch):
    """A sweep over the grid of `vary` ([(name, values)]); see sweep_specs, run_batch."""
    return run_batch(scenario, sweep_specs(vary, fixed), options, **batch)


def montecarlo(scenario, runs, seed, ranges=None, fixed=None, options=None, **batch):
    """A Monte Carlo of `runs` runs of seed `seed`; see montecarlo_specs, run_batch."""
    scenario = _scenario_of(scenario)
    return run_batch(scenario, montecarlo_specs(scenario, runs, seed, ranges, fixed), options,
                     **batch)


def _scenario_of(scenario):
    return load_scenario(scenario) if isinstance(scenario, (str, Path)) else scenario


# ------------------------------------------------------------------------------------------
# Writing the rows
# ------------------------------------------------------------------------------------------

def _cell(value):
    if value is None:
        return ""
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, (float, np.floating)):
        return "" if math.isnan(value) else repr(float(value))
    return str(value)


def write_csv(path, batch):
    """The rows of `batch` as CSV (floats written to round-trip exactly; empty: no value)."""
    path = Path(path)
    with path.open("w", newline="", encoding="utf-8") as f:
        writer = csv.writer(f)
        writer.writerow(batch.columns)
        for row in batch.rows:
            writer.writerow([_cell(row.get(column)) for column in batch.columns])
    return path


def write_parquet(path, batch):
    """The rows of `batch` as Parquet when pyarrow can be imported; returns the path or None."""
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return None
    columns = {}
    for column in batch.columns:
        cells = [row.get(column) for row in batch.rows]
        if all(c is None or isinstance(c, (int, float, np.integer, np.floating))
               and not isinstance(c, bool) for c in cells):
            kind = (pa.int64() if column in ("run", "seed") else pa.float64())
            columns[column] = pa.array([None if c is None else c for c in cells], type=kind)
        else:
            columns[column] = pa.array([None if c is None else _cell(c) for c in cells],
                                       type=pa.string())
    pq.write_table(pa.table(columns), str(path))
    return Path(path)


def read_rows(path):
    """The rows of a CSV written by write_csv, as dicts of strings."""
    with Path(path).open(newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))
