"""The FMUs on other platforms than the build's: portable sources and old Linux systems.

- Each FMU's sources/ compiles on its own, as a tool that builds source FMUs would
  (the files of SourceFiles, nothing else), with gcc, clang and MinGW-w64 at
  -std=c99 -Wall -Wextra -pedantic -Werror.
- The macOS command of docs/INTEROP.md, run on Linux with clang (the substitutions
  are LINUX_FOR_MACOS), rebuilds a binary that simulates like the shipped one.
- The Linux binaries (2.0 linux64; 3.0 x86_64-linux and aarch64-linux) load on old
  distributions: no glibc symbol version above GLIBC_2.17, no shared library other than
  libc and libm.
"""
import ctypes
import re
import shutil
import subprocess
import zipfile
from pathlib import Path

import fmpy
import numpy as np
import pytest

from orchestration.fmus import FMUS, fmu_path

REPOSITORY = Path(__file__).resolve().parents[1]
STRICT = ["-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror", "-O2"]
COMPILERS = {"gcc": ["-shared", "-fPIC", "-lm"], "clang": ["-shared", "-fPIC", "-lm"],
             "x86_64-w64-mingw32-gcc": ["-shared", "-static-libgcc"]}
OLDEST_GLIBC = (2, 17)  # CentOS 7, Debian 8, Ubuntu 14.04
ALLOWED_LIBRARIES = {"libc.so.6", "libm.so.6"}
# what differs between the macOS command and its run here: the linker flag of a shared
# library, the platform folder and suffix, and libm, which macOS has in libSystem
LINUX_FOR_MACOS = [("-dynamiclib", "-shared -fPIC"), ("binaries/darwin64/", "binaries/linux64/"),
                   (".dylib", ".so"), (" sources/*.c", " sources/*.c -lm")]


def unpacked(name, folder):
    with zipfile.ZipFile(fmu_path(name)) as archive:
        archive.extractall(folder)
    return folder


def source_files(name):
    [configuration] = fmpy.read_model_description(str(fmu_path(name))).buildConfigurations
    [file_set] = configuration.sourceFileSets
    return file_set.sourceFiles


@pytest.mark.parametrize("name", FMUS)
def test_source_files_lists_every_c_file_of_sources(name, tmp_path):
    folder = unpacked(name, tmp_path)
    assert sorted(source_files(name)) == sorted(p.name for p in (folder / "sources").glob("*.c"))


@pytest.mark.parametrize("compiler", COMPILERS)
@pytest.mark.parametrize("name", FMUS)
def test_the_sources_compile_alone_at_c99_pedantic(name, compiler, tmp_path):
    if shutil.which(compiler) is None:
        pytest.skip(f"no {compiler}" + (" (Debian gcc-mingw-w64-x86-64)" if "mingw" in compiler else ""))
    sources = unpacked(name, tmp_path / "fmu") / "sources"
    binary = tmp_path / (f"{name}.dll" if "mingw" in compiler else f"{name}.so")
    subprocess.run([compiler, *STRICT, "-I", str(sources), *[str(sources / f) for f in source_files(name)],
                    *COMPILERS[compiler], "-o", str(binary)], check=True)
    if "mingw" in compiler:
        exports = subprocess.run(["x86_64-w64-mingw32-objdump", "-p", str(binary)], capture_output=True,
                                 text=True, check=True).stdout
        assert "fmi2DoStep" in exports and "fmi2Instantiate" in exports
    else:
        library = ctypes.CDLL(str(binary))
        library.fmi2GetVersion.restype = ctypes.c_char_p
        assert library.fmi2GetVersion() == b"2.0"


def macos_command():
    """The command of docs/INTEROP.md that rebuilds an FMU's binary on macOS."""
    text = (REPOSITORY / "docs" / "INTEROP.md").read_text()
    [command] = re.findall(r"^clang .*-dynamiclib.*$", text, flags=re.MULTILINE)
    return command


def test_the_macos_command_rebuilds_a_binary_that_simulates_like_the_shipped_one(tmp_path):
    if shutil.which("clang") is None:
        pytest.skip("no clang")
    command = macos_command()
    assert "binaries/darwin64/AttitudeLoop.dylib" in command
    for macos, linux in LINUX_FOR_MACOS:
        assert macos in command
        command = command.replace(macos, linux)
    folder = unpacked("AttitudeLoop", tmp_path / "AttitudeLoop")
    shipped = folder / "binaries" / "linux64" / "AttitudeLoop.so"
    shipped.rename(tmp_path / "shipped.so")
    subprocess.run(command, shell=True, cwd=folder, check=True)
    rebuilt = fmpy.simulate_fmu(str(folder), stop_time=20.0, output_interval=0.5)
    shutil.copy(tmp_path / "shipped.so", shipped)
    reference = fmpy.simulate_fmu(str(folder), stop_time=20.0, output_interval=0.5)
    for column in ("plant.Phi[1]", "plant.Phi[2]", "plant.Phi[3]", "controller.M_c[1]"):
        assert np.allclose(rebuilt[column], reference[column], rtol=1e-12, atol=1e-12), column


def glibc_versions(binary, objdump="objdump"):
    table = subprocess.run([objdump, "-T", str(binary)], capture_output=True, text=True, check=True).stdout
    return {tuple(int(part) for part in version.split("."))
            for version in re.findall(r"GLIBC_([0-9.]+)", table)}


def needed_libraries(binary, objdump="objdump"):
    headers = subprocess.run([objdump, "-p", str(binary)], capture_output=True, text=True, check=True).stdout
    return set(re.findall(r"NEEDED\s+(\S+)", headers))


# the Linux binaries of each edition, and the objdump that reads them (Debian binutils;
# binutils-aarch64-linux-gnu, which gcc-aarch64-linux-gnu brings)
LINUX_BINARIES = [(2, "linux64", "objdump"), (3, "x86_64-linux", "objdump"),
                  (3, "aarch64-linux", "aarch64-linux-gnu-objdump")]


@pytest.mark.parametrize("fmi_version, platform, objdump", LINUX_BINARIES)
@pytest.mark.parametrize("name", FMUS)
def test_the_linux_binary_loads_on_old_distributions(name, fmi_version, platform, objdump, tmp_path):
    if shutil.which(objdump) is None:
        pytest.skip(f"no {objdump}")
    with zipfile.ZipFile(fmu_path(name, fmi_version=fmi_version)) as archive:
        if f"binaries/{platform}/{name}.so" not in archive.namelist():
            pytest.skip(f"the FMU has no binaries/{platform} (built without its cross compiler)")
        binary = archive.extract(f"binaries/{platform}/{name}.so", tmp_path)
    versions = glibc_versions(binary, objdump)
    newest = max(versions)
    print(f"FMI {fmi_version} {platform}/{name}.so: newest symbol version GLIBC_{'.'.join(map(str, newest))}, "
          f"needs {sorted(needed_libraries(binary, objdump))}")
    assert versions and newest <= OLDEST_GLIBC, f"GLIBC_{'.'.join(map(str, newest))}"
    libraries = needed_libraries(binary, objdump)
    assert libraries <= ALLOWED_LIBRARIES, libraries - ALLOWED_LIBRARIES
