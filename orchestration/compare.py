"""Compare a result CSV with a reference CSV, signal by signal.

Both files follow FMPy's CSV conventions (a first column "time", quoted names; see
fmpy.util.read_csv). The result is interpolated linearly onto the reference's times; a
signal passes where |result − reference| ≤ atol + rtol·|reference| at every reference time.
A signal's worst point is where that ratio of deviation to tolerance is largest.
CompareError: the files cannot be compared at all (the command line's exit status 4).
"""

from dataclasses import dataclass

import numpy as np
from fmpy.util import read_csv


class CompareError(ValueError):
    """The files cannot be compared: not CSV files of numbers with a header line whose first
    column is "time", a signal missing from either, a time span not covered."""


@dataclass
class Deviation:
    """A signal that leaves its tolerance, at its worst point (time in s)."""
    signal: str
    time: float
    value: float
    reference: float
    tolerance: float

    def __str__(self):
        return (f"{self.signal}: at t = {self.time:.10g} s the result is {self.value:.10g}, "
                f"the reference {self.reference:.10g} (|difference| "
                f"{abs(self.value - self.reference):.3g} > tolerance {self.tolerance:.3g})")


def compare_files(result_file, reference_file, rtol=1e-6, atol=1e-9, columns=None):
    """Compare two CSV files; see compare."""
    return compare(_read(result_file), _read(reference_file), rtol, atol, columns)


def _read(path):
    try:
        values = read_csv(path)
    except FileNotFoundError:
        raise CompareError(f"{path}: no such file.") from None
    except (ValueError, IndexError) as error:
        raise CompareError(f"{path}: not a CSV file of numbers with a header line ({error}).") from None
    if values.dtype.names is None or values.dtype.names[0] != "time" or values.size == 0:
        raise CompareError(f'{path}: expected a header line whose first column is "time", '
                           "then at least one row.")
    return values.reshape(-1)


def compare(result, reference, rtol=1e-6, atol=1e-9, columns=None):
    """The signals of `reference` (or only `columns`) that `result` does not match.

    Returns (compared signal names, [Deviation]). Raises CompareError when a signal is
    missing from either side or the result does not cover the reference's time span.
    """
    names = [n for n in reference.dtype.names if n != "time"] if columns is None else list(columns)
    for side, values in (("result", result), ("reference", reference)):
        missing = [n for n in names if n not in values.dtype.names]
        if missing:
            raise CompareError(f"Not in the {side}: {', '.join(missing)}.")
    time, reference_time = result["time"], reference["time"]
    if reference_time[0] < time[0] or reference_time[-1] > time[-1]:
        raise CompareError(f"The result covers {time[0]:g} s to {time[-1]:g} s, the reference "
                         f"{reference_time[0]:g} s to {reference_time[-1]:g} s.")
    deviations = []
    for name in names:
        value = np.interp(reference_time, time, result[name])
        expected = reference[name]
        tolerance = atol + rtol * np.abs(expected)
        difference = np.abs(value - expected)
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.where(difference == 0.0, 0.0, difference / tolerance)
        worst = int(np.argmax(ratio))
        if not ratio[worst] <= 1.0:     # also catches NaN
            deviations.append(Deviation(name, float(reference_time[worst]), float(value[worst]),
                                        float(expected[worst]), float(tolerance[worst])))
    return names, deviations
