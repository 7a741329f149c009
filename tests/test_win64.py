"""The win64 binaries of the FMUs, run under Wine by the importer of tests/c/fmu_driver.c.

The same driver source is built twice: natively (it dlopens binaries/linux64) and with
MinGW-w64 (it LoadLibrary's binaries/win64, run by Wine). Both run the same parameter
files, written here from the scenarios' .ssv files, and the same checks; the Windows
results must equal the linux64 ones to 1e-12 and the logged messages must be the same
text. Wine starts are slow (about 8 s the first time, with a new WINEPREFIX), so the
whole Windows run is one Wine invocation.
"""
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

import fmpy
import numpy as np
import pytest

from orchestration.fmus import FMUS, fmu_path
from orchestration.master import Master
from orchestration.scenario import load_scenario

REPOSITORY = Path(__file__).resolve().parents[1]
DRIVER_SOURCES = [REPOSITORY / "tests" / "c" / name
                  for name in ("fmu_driver.c", "fmu_loader.c", "shared_library.c", "scenario.c")]
SCENARIOS = ("paper-tracking", "problem1-euler", "problem2-rodrigues")
RUNS = ("closed-loop", "loop-fmu", "open-loop")
MINGW = shutil.which("x86_64-w64-mingw32-gcc")
WINE = shutil.which("wine")
TOLERANCE = 1e-12  # rad (and the same bound on every other output)

needs_mingw = pytest.mark.skipif(MINGW is None, reason="needs the Debian package gcc-mingw-w64-x86-64")
needs_wine = pytest.mark.skipif(MINGW is None or WINE is None,
                                reason="needs the Debian packages gcc-mingw-w64-x86-64 and wine64")


def _bits(value):
    return "0x%016x" % struct.unpack("<Q", struct.pack("<d", float(value)))[0]


def write_parameter_file(name, path):
    """The scenario's stop time, step, record interval and parameter values (as converted
    by the project's master from the .ssv files) in the driver's format."""
    scenario = load_scenario(name)
    with Master(scenario) as master:
        values = master.parameter_values({})
    lines = [f"stop {_bits(scenario.stop_time)}", f"step {_bits(scenario.step_size)}",
             f"record {scenario.record_interval}"]
    lines += [f"{component} {variable} {_bits(value)}"
              for component, pairs in values.items() for variable, value in pairs]
    path.write_text("\n".join(lines) + "\n")


def windows_path(path):
    """The path as a Windows program under Wine sees it (drive Z: is the root folder)."""
    return "Z:" + str(path)


@pytest.fixture(scope="module")
def workspace(tmp_path_factory):
    """Unpacked FMUs and parameter files."""
    root = tmp_path_factory.mktemp("win64")
    for name in FMUS:
        with zipfile.ZipFile(fmu_path(name)) as archive:
            archive.extractall(root / "fmus" / name)
    for name in SCENARIOS:
        write_parameter_file(name, root / f"{name}.params")
    return root


def build_driver(compiler, output, workspace, *flags):
    headers = workspace / "fmus" / "SpacecraftPlant" / "sources"  # fmi2Functions.h, as shipped
    subprocess.run([compiler, "-std=c99", "-O2", "-Wall", "-Wextra", "-Wshadow", "-Werror",
                    "-I", str(REPOSITORY / "tests" / "c"), "-I", str(headers),
                    *map(str, DRIVER_SOURCES), *flags, "-o", str(output)], check=True)
    return output


def run_driver(command, workspace, out, path=str, environment=None):
    """The driver on every scenario and the checks; `path` maps a path to the driver's view."""
    out.mkdir()
    run = subprocess.run([*command, path(workspace / "fmus"), path(out),
                          *[path(workspace / f"{name}.params") for name in SCENARIOS], "--checks"],
                         capture_output=True, text=True, timeout=900, env=environment)
    assert run.returncode == 0, run.stdout + run.stderr
    return run.stdout


@pytest.fixture(scope="module")
def linux64_results(workspace):
    driver = build_driver(shutil.which("cc") or "gcc", workspace / "fmu_driver", workspace, "-ldl", "-lm")
    assert run_driver([str(driver)], workspace, workspace / "linux64").startswith("default: ")
    return workspace / "linux64"


@pytest.fixture(scope="module")
def win64_results(workspace):
    driver = build_driver(MINGW, workspace / "fmu_driver.exe", workspace, "-static-libgcc")
    prefix = os.environ.get("ATTITUDE_WINEPREFIX", str(Path(tempfile.gettempdir()) / "attitude-fmu-wineprefix"))
    environment = dict(os.environ, WINEPREFIX=prefix, WINEDEBUG="-all")
    output = run_driver([WINE, str(driver)], workspace, workspace / "win64", windows_path, environment)
    assert "default: SpacecraftPlant AttitudeController AttitudeLoop" in output
    return workspace / "win64"


def read_csv(path):
    with open(path) as file:
        header = file.readline().strip().split(",")
    return header, np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)


@needs_mingw
@pytest.mark.parametrize("integer_enumerations", [False, True])
@pytest.mark.parametrize("name", FMUS)
def test_every_fmu_carries_linux64_and_win64(name, integer_enumerations):
    with zipfile.ZipFile(fmu_path(name, integer_enumerations)) as archive:
        binaries = sorted(n for n in archive.namelist() if n.startswith("binaries/") and not n.endswith("/"))
    assert binaries == [f"binaries/linux64/{name}.so", f"binaries/win64/{name}.dll"]
    assert set(fmpy.supported_platforms(str(fmu_path(name, integer_enumerations)))) == {"c-code", "linux64", "win64"}


@needs_wine
@pytest.mark.parametrize("scenario", SCENARIOS)
def test_the_win64_results_equal_the_linux64_results(linux64_results, win64_results, scenario):
    differences = {}
    for run in RUNS:
        header, linux = read_csv(linux64_results / f"{scenario}-{run}.csv")
        windows_header, windows = read_csv(win64_results / f"{scenario}-{run}.csv")
        assert windows_header == header and windows.shape == linux.shape and len(linux) > 100
        assert np.all(np.isfinite(linux))
        differences[run] = float(np.max(np.abs(windows - linux)))
    print(f"{scenario}: max |win64 - linux64| " + ", ".join(f"{run} {d:.3g}" for run, d in differences.items()))
    assert max(differences.values()) <= TOLERANCE, differences


@needs_wine
def test_the_checks_pass_on_win64_with_the_linux64_messages(linux64_results, win64_results):
    """Bad calls and bad inputs refused with the same status and the same message text (the
    printf formats: %zu, %g of 1e-05, nan and inf), FMU-state round trip, 100 cycles."""
    linux = (linux64_results / "checks.log").read_text().splitlines()
    windows = (win64_results / "checks.log").read_text().splitlines()
    assert windows == linux
    refusals = [line for line in linux if line.split(" | ")[1] in ("fmi2Error", "fmi2Warning")]
    assert len(refusals) >= 12
    assert "communicationStepSize = -1e-05 must be > 0" in "\n".join(windows)
    assert "J[1,1] = nan is not a finite number" in "\n".join(windows)
    assert "(1..4)" in "\n".join(windows)
    assert "2 of 2 continuations bit-identical" in "\n".join(windows)
    assert sum("100 instantiate/free cycles | 100 identical" in line for line in windows) == 3


def test_the_drivers_closed_loop_is_the_project_masters(linux64_results):
    """The driver couples the FMUs as orchestration.master does (Gauss-Seidel, same record
    interval): what is compared across platforms is the project's co-simulation, bit for bit."""
    with Master(load_scenario("problem1-euler")) as master:
        reference = master.run().values
    header, driver = read_csv(linux64_results / "problem1-euler-closed-loop.csv")
    assert np.array_equal(driver[:, 0], reference["time"])
    compared = 0
    for column, qualified in enumerate(header[1:], start=1):
        name = qualified.split(".", 1)[1]
        if name in reference.dtype.names:
            assert np.array_equal(driver[:, column], reference[name]), name  # the same calls, the same bits
            compared += 1
    assert compared >= 19


# the DLLs of every Windows since Vista that a program may import, and the C runtime of MinGW-w64
WINDOWS_SYSTEM_DLLS = {"KERNEL32.dll", "msvcrt.dll"}
FMI2_FUNCTIONS = {
    "fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2SetDebugLogging", "fmi2Instantiate", "fmi2FreeInstance",
    "fmi2SetupExperiment", "fmi2EnterInitializationMode", "fmi2ExitInitializationMode", "fmi2Terminate",
    "fmi2Reset", "fmi2GetReal", "fmi2GetInteger", "fmi2GetBoolean", "fmi2GetString", "fmi2SetReal",
    "fmi2SetInteger", "fmi2SetBoolean", "fmi2SetString", "fmi2GetFMUstate", "fmi2SetFMUstate",
    "fmi2FreeFMUstate", "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate", "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative", "fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives",
    "fmi2DoStep", "fmi2CancelStep", "fmi2GetStatus", "fmi2GetRealStatus", "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus", "fmi2GetStringStatus"}


def dll_imports_and_exports(path):
    """The DLLs the PE file imports and the names it exports (x86_64-w64-mingw32-objdump -p)."""
    dump = subprocess.run(["x86_64-w64-mingw32-objdump", "-p", str(path)], capture_output=True, text=True,
                          check=True).stdout
    imports = {line.split("DLL Name:")[1].strip() for line in dump.splitlines() if "DLL Name:" in line}
    table = dump.split("[Ordinal/Name Pointer] Table", 1)[1].split("\n\n", 1)[0]
    exports = {line.split()[-1] for line in table.splitlines() if line.strip().startswith("[")}
    return imports, exports


@needs_mingw
@pytest.mark.parametrize("name", FMUS)
def test_the_dll_imports_windows_system_dlls_only_and_exports_the_fmi2_functions_undecorated(name, tmp_path):
    with zipfile.ZipFile(fmu_path(name)) as archive:
        archive.extract(f"binaries/win64/{name}.dll", tmp_path)
    imports, exports = dll_imports_and_exports(tmp_path / "binaries" / "win64" / f"{name}.dll")
    print(f"{name}.dll imports {sorted(imports)}; exports {len(exports)} names")
    assert imports <= WINDOWS_SYSTEM_DLLS, imports - WINDOWS_SYSTEM_DLLS
    assert FMI2_FUNCTIONS <= exports, FMI2_FUNCTIONS - exports
    assert all(export.startswith("fmi2") and export.isalnum() for export in exports), exports  # no _x or x@n


@needs_mingw
@pytest.mark.parametrize("name", FMUS)
def test_both_platforms_share_one_model_description(name):
    """One modelDescription.xml whose GUID both binaries carry; the integer-enumerations
    flavour differs in its XML only."""
    with zipfile.ZipFile(fmu_path(name)) as archive, \
            zipfile.ZipFile(fmu_path(name, integer_enumerations=True)) as flavour:
        assert [n for n in archive.namelist() if n.endswith(".xml")] == ["modelDescription.xml"]
        guid = fmpy.read_model_description(str(fmu_path(name))).guid
        for binary in (f"binaries/linux64/{name}.so", f"binaries/win64/{name}.dll"):
            assert guid.encode() in archive.read(binary), binary
            assert archive.read(binary) == flavour.read(binary), binary


def test_without_the_cross_compiler_the_build_says_so_in_one_line(tmp_path):
    """No silent half-FMU: a configuration without MinGW-w64 (here: pointed at a missing
    one) says in one line that the FMUs carry linux64 only, and builds no win64 project."""
    configure = subprocess.run(["cmake", "-S", str(REPOSITORY), "-B", str(tmp_path / "build"),
                                f"-DPython3_EXECUTABLE={sys.executable}", f"-DFMU_OUTPUT_DIR={tmp_path / 'fmus'}",
                                f"-DMINGW_W64_GCC={tmp_path / 'missing' / 'x86_64-w64-mingw32-gcc'}"],
                               capture_output=True, text=True, check=True)
    output = configure.stdout + configure.stderr
    [line] = [line for line in output.splitlines() if "win64" in line]
    assert line.startswith("win64: no x86_64-w64-mingw32-gcc, so the FMUs carry binaries/linux64 only")
    assert not (tmp_path / "build" / "win64").exists()
