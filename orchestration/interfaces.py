"""The FMI interfaces a scenario runs through, and the solvers of model exchange: the
names the command line offers, kept apart from the masters so that `--help` imports
neither NumPy nor FMPy."""

INTERFACES = ("co-simulation", "model-exchange")
"""co-simulation: orchestration.master (fixed communication steps, inputs held);
model-exchange: orchestration.model_exchange (one continuous system, one solver)."""

SOLVERS = ("cvode", "DOP853", "RK45", "Radau", "BDF", "LSODA")
"""Model exchange: FMPy's CVode, or a method of scipy's solve_ivp."""

DEFAULT_RTOL = 1e-10
"""Model exchange: the solver's relative tolerance."""
