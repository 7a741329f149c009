"""Where the FMUs of the project are found."""

import os
from pathlib import Path

MODELS = ("SpacecraftPlant", "AttitudeController")
"""The models a scenario's components are made of."""

FMUS = MODELS + ("AttitudeLoop",)
"""Every FMU the build makes: the two models and their closed loop as one FMU."""

ENVIRONMENT_VARIABLE = "ATTITUDE_FMU_DIR"

INTEGER_ENUMERATIONS = "integer-enumerations"
"""The sub-folder of the flavour whose Enumerations are declared Integer (same binaries),
for importers that cannot set Enumerations: libcosim, Ecos, INTO-CPS Maestro."""

FMI3 = "fmi3"
"""The sub-folder of the FMI 3.0 editions (same tables and model code, arrays for the vectors)."""

PACKAGE_DIR = Path(__file__).resolve().parent


def fmu_folders():
    """The folders searched for the FMUs, in order.

    The folder named by the environment variable ATTITUDE_FMU_DIR when it is set (and then
    only that one, so that a wrong setting is not hidden by another copy); otherwise the
    package's data folder orchestration/_fmus/ (where the wheel ships them), then the
    repository's fmus/ folder two levels above this module (a source checkout).
    """
    if os.environ.get(ENVIRONMENT_VARIABLE):
        return [Path(os.environ[ENVIRONMENT_VARIABLE])]
    return [PACKAGE_DIR / "_fmus", PACKAGE_DIR.parent / "fmus"]


def fmu_path(name, integer_enumerations=False, fmi_version=2):
    """The path of the FMU `name`, one of FMUS; with integer_enumerations, of its flavour
    whose Enumeration parameters are declared Integer; with fmi_version 3, of its FMI 3.0
    edition.

    Raises FileNotFoundError naming the places searched and how to build the FMUs.
    """
    if name not in FMUS:
        raise ValueError(f"Unknown FMU {name!r}: expected one of {', '.join(FMUS)}.")
    if fmi_version not in (2, 3) or (fmi_version == 3 and integer_enumerations):
        raise ValueError(f"No FMI {fmi_version} edition{' with Integer enumerations' if integer_enumerations else ''}.")
    flavour = FMI3 if fmi_version == 3 else INTEGER_ENUMERATIONS if integer_enumerations else ""
    candidates = [folder / flavour / f"{name}.fmu" for folder in fmu_folders()]
    for path in candidates:
        if path.is_file():
            return path
    searched = "".join(f"\n  {path}" for path in candidates)
    raise FileNotFoundError(
        f"{name}.fmu not found. Searched:{searched}\n"
        "Build the FMUs in the repository with\n"
        "  cmake -S . -B build && cmake --build build\n"
        f"(they appear in fmus/), or set {ENVIRONMENT_VARIABLE} to a folder that holds them.")
