"""The FMI interfaces a scenario runs through, the couplings and engines of co-simulation
and the solvers of model exchange: the names the command line offers, kept apart from the
masters so that `--help` imports neither NumPy nor FMPy."""

INTERFACES = ("co-simulation", "model-exchange")
"""co-simulation: orchestration.master (fixed communication steps, inputs held);
model-exchange: orchestration.model_exchange (one continuous system, one solver)."""

SOLVERS = ("cvode", "DOP853", "RK45", "Radau", "BDF", "LSODA")
"""Model exchange: FMPy's CVode, or a method of scipy's solve_ivp."""

DEFAULT_RTOL = 1e-10
"""Model exchange: the solver's relative tolerance."""

COUPLINGS = ("hold", "derivatives", "extrapolate")
"""Co-simulation: the torque over a step held at its value at t_k, interpolated with the
controller's derivative dM_c/dt, or extrapolated from the last two communication points."""

ENGINES = ("master", "loop")
"""Co-simulation: the two-FMU fmpy master, or the plant-controller pair in the AttitudeLoop
FMU (orchestration.loop_engine)."""

FMI_VERSIONS = (2, 3)
"""The editions of the project's FMUs a scenario runs: FMI 2.0 (fmus/) or 3.0 (fmus/fmi3/)."""
