"""The FMI 3.0 editions' x86_64-windows and aarch64-linux binaries, run by the importer of
tests/c/fmu_driver.c under Wine and qemu-user.

The same driver source (tests/platform_driver.py), which drives the 3.0 editions through
fmi3InstantiateCoSimulation, fmi3Get/SetFloat64 on whole arrays and fmi3DoStep
(tests/c/fmu3_loader.c), is built natively, with MinGW-w64 and with gcc-aarch64-linux-gnu.
Every build runs every shipped scenario and the checks once (one Wine start, one qemu
run); the results must equal the native x86_64-linux ones to 1e-12 and the refusals must
log the same text. The native run of the 2.0 editions through the same driver must give
the same results as the 3.0 one.
"""
import shutil
import subprocess
import sys
import zipfile

import pytest

from orchestration.fmus import FMUS, fmu_path
from platform_driver import (MINGW, NATIVE_COMPILER, REPOSITORY, SCENARIOS, TOLERANCE, WINDOWS_SYSTEM_DLLS, WINE,
                             build_driver, check_lines, dll_imports_and_exports, largest_differences,
                             make_workspace, run_driver, wine_environment, windows_path)

AARCH64_GCC = shutil.which("aarch64-linux-gnu-gcc")
QEMU = shutil.which("qemu-aarch64")
AARCH64_ROOT = "/usr/aarch64-linux-gnu"  # the aarch64 libc that gcc-aarch64-linux-gnu installs, for qemu -L
PLATFORMS = ("x86_64-linux", "x86_64-windows", "aarch64-linux")
CROSS = {"x86_64-windows": (MINGW, WINE, "gcc-mingw-w64-x86-64 and wine64"),
         "aarch64-linux": (AARCH64_GCC, QEMU, "gcc-aarch64-linux-gnu and qemu-user")}
FMI3_FUNCTIONS = {
    "fmi3GetVersion", "fmi3SetDebugLogging", "fmi3InstantiateModelExchange", "fmi3InstantiateCoSimulation",
    "fmi3FreeInstance", "fmi3EnterInitializationMode", "fmi3ExitInitializationMode", "fmi3Terminate", "fmi3Reset",
    "fmi3GetFloat64", "fmi3SetFloat64", "fmi3GetInt32", "fmi3SetInt32", "fmi3GetInt64", "fmi3SetInt64",
    "fmi3GetBoolean", "fmi3SetBoolean", "fmi3DoStep", "fmi3GetFMUState", "fmi3SetFMUState", "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize", "fmi3SerializeFMUState", "fmi3DeserializeFMUState", "fmi3GetContinuousStates",
    "fmi3GetContinuousStateDerivatives", "fmi3GetEventIndicators", "fmi3CompletedIntegratorStep"}


def needs(platform):
    compiler, runner, packages = CROSS[platform]
    return pytest.mark.skipif(compiler is None or runner is None, reason=f"needs the Debian packages {packages}")


@pytest.fixture(scope="module")
def workspace(tmp_path_factory):
    return make_workspace(tmp_path_factory.mktemp("fmi3-platforms"), fmi_version=3)


def native_driver(workspace):
    return build_driver(NATIVE_COMPILER, workspace / "fmu_driver", workspace, "-ldl", "-lm")


def run_on(platform, workspace):
    """The driver built for `platform` on the workspace's FMUs: the folder of its results."""
    out = workspace / platform
    if platform == "x86_64-linux":
        output = run_driver([str(native_driver(workspace))], workspace, out)
    elif platform == "x86_64-windows":
        driver = build_driver(MINGW, workspace / "fmu_driver.exe", workspace, "-static-libgcc")
        output = run_driver([WINE, str(driver)], workspace, out, windows_path, wine_environment())
    else:
        # no fused multiply-add, as the FMUs' aarch64 binaries (cmake/toolchain-aarch64-linux-gnu.cmake)
        driver = build_driver(AARCH64_GCC, workspace / "fmu_driver-aarch64", workspace, "-ffp-contract=off",
                              "-ldl", "-lm")
        output = run_driver([QEMU, "-L", AARCH64_ROOT, str(driver)], workspace, out)
    assert output.startswith(f"FMI 3.0, {platform}: SpacecraftPlant AttitudeController AttitudeLoop"), output
    return out


@pytest.fixture(scope="module")
def results(workspace):
    """The results of each platform's run, made when a test first asks for them."""
    made = {}

    def of(platform):
        if platform not in made:
            made[platform] = run_on(platform, workspace)
        return made[platform]
    return of


@pytest.mark.parametrize("name", FMUS)
def test_every_fmi3_fmu_carries_the_three_platforms(name):
    if MINGW is None or AARCH64_GCC is None:
        pytest.skip("needs the cross compilers gcc-mingw-w64-x86-64 and gcc-aarch64-linux-gnu")
    with zipfile.ZipFile(fmu_path(name, fmi_version=3)) as archive:
        binaries = sorted(n for n in archive.namelist() if n.startswith("binaries/") and not n.endswith("/"))
        token = fmu_token(archive)
        assert binaries == [f"binaries/aarch64-linux/{name}.so", f"binaries/x86_64-linux/{name}.so",
                            f"binaries/x86_64-windows/{name}.dll"]
        for binary in binaries:
            assert token.encode() in archive.read(binary), binary  # built from the same table


def fmu_token(archive):
    description = archive.read("modelDescription.xml").decode()
    return description.split('instantiationToken="', 1)[1].split('"', 1)[0]


@pytest.mark.parametrize("platform", [pytest.param(p, marks=needs(p)) for p in CROSS])
@pytest.mark.parametrize("scenario", SCENARIOS)
def test_the_results_equal_the_x86_64_linux_results(results, platform, scenario):
    differences = largest_differences(results(platform), results("x86_64-linux"), scenario)
    print(f"{scenario}: max |{platform} - x86_64-linux| "
          + ", ".join(f"{run} {d:.3g}" for run, d in differences.items()))
    assert max(differences.values()) <= TOLERANCE, differences


@pytest.mark.parametrize("platform", [pytest.param(p, marks=needs(p)) for p in CROSS])
def test_the_checks_pass_with_the_x86_64_linux_messages(results, platform):
    """Bad calls and bad inputs refused with the same status and message text, FMU-state
    round trip bit-identical, 100 instantiate/free cycles of each FMU."""
    native, other = check_lines(results("x86_64-linux")), check_lines(results(platform))
    assert other == native
    text = "\n".join(other)
    refusals = [line for line in other if line.split(" | ")[1] in ("fmi3Error", "fmi3Warning")]
    assert len(refusals) >= 16
    for message in ("fmi3InstantiateCoSimulation: instantiationToken does not match",
                    "fmi3DoStep: illegal call in state instantiated",
                    "fmi3SetInt64: parameterization = 5 is not a value of Parameterization (1..4)",
                    "fmi3SetFloat64: J[1,1] = nan is not a finite number",
                    "fmi3SetFloat64: Lambda[1] = inf is not a finite number",
                    "communicationStepSize = -1e-05 must be > 0",
                    "fmi3GetFloat64: value reference 100000 is not a Float64 variable",
                    "fmi3DeserializeFMUState: the blob is corrupted (checksum mismatch)",
                    "2 of 2 continuations bit-identical"):
        assert message in text, message
    assert sum("100 instantiate/free cycles | 100 identical" in line for line in other) == 3


def test_the_fmi3_editions_give_the_fmi2_results_through_the_same_driver(results, tmp_path):
    """The same calls on the 2.0 editions (scalars) and the 3.0 ones (whole arrays) give
    the same numbers: the driver's array mapping changes nothing."""
    fmi2 = make_workspace(tmp_path, fmi_version=2)
    run_driver([str(native_driver(fmi2))], fmi2, fmi2 / "linux64")
    for scenario in SCENARIOS:
        differences = largest_differences(results("x86_64-linux"), fmi2 / "linux64", scenario)
        print(f"{scenario}: max |FMI 3.0 - FMI 2.0| " + ", ".join(f"{r} {d:.3g}" for r, d in differences.items()))
        assert max(differences.values()) <= TOLERANCE, differences


@pytest.mark.skipif(MINGW is None, reason="needs the Debian package gcc-mingw-w64-x86-64")
@pytest.mark.parametrize("name", FMUS)
def test_the_dll_imports_windows_system_dlls_only_and_exports_the_fmi3_functions_undecorated(name, tmp_path):
    with zipfile.ZipFile(fmu_path(name, fmi_version=3)) as archive:
        dll = archive.extract(f"binaries/x86_64-windows/{name}.dll", tmp_path)
    imports, exports = dll_imports_and_exports(dll)
    print(f"{name}.dll imports {sorted(imports)}; exports {len(exports)} names")
    assert imports <= WINDOWS_SYSTEM_DLLS, imports - WINDOWS_SYSTEM_DLLS
    assert FMI3_FUNCTIONS <= exports, FMI3_FUNCTIONS - exports
    assert all(export.startswith("fmi3") and export.isalnum() for export in exports), exports


def test_without_a_cross_compiler_the_build_says_which_platform_it_skips(tmp_path):
    """No silent half-FMU: a configuration without the cross compilers (here: pointed at
    missing ones) says in one line per platform what the FMUs lack, and builds no cross project."""
    missing = tmp_path / "missing"
    configure = subprocess.run(["cmake", "-S", str(REPOSITORY), "-B", str(tmp_path / "build"),
                                f"-DPython3_EXECUTABLE={sys.executable}", f"-DFMU_OUTPUT_DIR={tmp_path / 'fmus'}",
                                f"-DWIN64_CROSS_COMPILER={missing / 'x86_64-w64-mingw32-gcc'}",
                                f"-DAARCH64_CROSS_COMPILER={missing / 'aarch64-linux-gnu-gcc'}"],
                               capture_output=True, text=True, check=True)
    lines = (configure.stdout + configure.stderr).splitlines()
    assert [line for line in lines if "win64" in line] == [
        "win64: no x86_64-w64-mingw32-gcc, so the FMUs carry no binaries/win64 and binaries/x86_64-windows "
        "(install gcc-mingw-w64-x86-64 for them, then configure again)"]
    assert [line for line in lines if "aarch64" in line] == [
        "aarch64: no aarch64-linux-gnu-gcc, so the FMUs carry no binaries/aarch64-linux "
        "(install gcc-aarch64-linux-gnu for them, then configure again)"]
    assert not (tmp_path / "build" / "win64").exists() and not (tmp_path / "build" / "aarch64").exists()
