#!/usr/bin/env bash
# Build the Reference FMUs' fmusim (the reference FMI 3.0 importer) for
# tests/interop/test_interop_fmusim.py, which runs when FMUSIM names the binary.
#
#   scripts/build-fmusim.sh SOURCES [PREFIX]
#
# SOURCES: a checkout of https://github.com/modelica/Reference-FMUs at tag v0.0.39, the
# last release with fmusim/ (v0.0.40 removed it). PREFIX (default /opt/tools/fmusim)
# receives bin/fmusim. fmusim's own CMake superbuild downloads cvode, libxml2 and zlib;
# this script uses Debian's instead (sundials 6.4: SUN_COMM_NULL, sundials 7's name for
# "no MPI communicator", is NULL there), and builds with one gcc call.
set -euo pipefail

SOURCES="${1:?usage: scripts/build-fmusim.sh REFERENCE_FMUS_CHECKOUT [PREFIX]}"
PREFIX="${2:-/opt/tools/fmusim}"
PACKAGES=(gcc libxml2-dev zlib1g-dev libminizip-dev libsundials-dev)

if ! dpkg -s "${PACKAGES[@]}" >/dev/null 2>&1; then
    apt-get update -qq
    apt-get install -y -qq "${PACKAGES[@]}"
fi

cd "$SOURCES/fmusim"
mkdir -p "$PREFIX/bin"
gcc -O2 -o "$PREFIX/bin/fmusim" '-DFMUSIM_VERSION="0.0.39"' -DSUN_COMM_NULL=NULL \
    -I. -I../include -I/usr/include/libxml2 -I/usr/include/minizip \
    ../src/FMI.c ../src/FMI1.c ../src/FMI2.c ../src/FMI3.c \
    ../src/structured_variable_name.yy.c ../src/structured_variable_name.tab.c \
    csv.c FMIUtil.c FMIEuler.c FMICVode.c FMIModelDescription.c FMIRecorder.c FMIZip.c \
    FMISimulation.c FMIStaticInput.c FMI1CSSimulation.c FMI1MESimulation.c \
    FMI2CSSimulation.c FMI2MESimulation.c FMI3CSSimulation.c FMI3MESimulation.c \
    fmusim.c miniunzip.c \
    -lxml2 -lminizip -lz -lsundials_cvode -lsundials_nvecserial -ldl -lm
"$PREFIX/bin/fmusim" --version
