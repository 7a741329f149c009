#!/usr/bin/env bash
# Install the third-party co-simulation engines used by tests/interop/.
#
#   scripts/install-engines.sh [PYTHON]          (or INTEROP_PYTHON=... scripts/install-engines.sh)
#
# PYTHON is the interpreter of the virtual environment the interop tests run in
# (default: $INTEROP_PYTHON, else python3). Everything comes from the package
# registries (PyPI, Maven Central, Debian apt); nothing is downloaded from elsewhere.
# Idempotent: every step checks first and does nothing when already done.
#
#   PyPI   : fmpy==0.3.32, numpy, scipy (the attitude comparisons of the FMI 3.0 tests), pytest,
#            libcosimpy==0.0.6 (libcosim), ecospy==0.7.2 (Ecos)
#   Debian : libtbb12 (needed by Ecos' native library), a Java >= 11 runtime and maven if absent
#   Maven  : org.into-cps.maestro:maestro:3.1.1:jar:jar-with-dependencies (single artifact)
#
# The Maestro jar is placed in $INTEROP_ENGINES_DIR (default ~/.cache/spacecraft-interop);
# the tests find it there or through $MAESTRO_JAR.
set -euo pipefail

PY="${1:-${INTEROP_PYTHON:-python3}}"
ENGINES_DIR="${INTEROP_ENGINES_DIR:-$HOME/.cache/spacecraft-interop}"
MAESTRO_VERSION=3.1.1
MAESTRO_JAR="$ENGINES_DIR/maestro-$MAESTRO_VERSION-jar-with-dependencies.jar"

log() { printf '[install-engines] %s\n' "$*"; }

# ---------------------------------------------------------------- apt (once)
APT_UPDATED=0
apt_install() {
    if ! command -v apt-get >/dev/null 2>&1; then
        log "apt-get not available: please install $* by hand"; return 1
    fi
    local SUDO=""
    if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
    if [ "$APT_UPDATED" -eq 0 ]; then
        $SUDO apt-get update -qq
        APT_UPDATED=1
    fi
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "$@"
}

# ---------------------------------------------------------------- Python packages
log "python: $PY ($("$PY" --version 2>&1))"
PIP_PKGS=(fmpy==0.3.32 numpy scipy pytest libcosimpy==0.0.6 ecospy==0.7.2)
if "$PY" - <<'EOF' >/dev/null 2>&1
import importlib.metadata as m
want = {"fmpy": "0.3.32", "libcosimpy": "0.0.6", "ecospy": "0.7.2"}
for name, ver in want.items():
    assert m.version(name) == ver, name
import numpy, pytest, scipy  # noqa: F401
EOF
then
    log "python packages already installed"
else
    log "pip install ${PIP_PKGS[*]}"
    "$PY" -m pip install --disable-pip-version-check -q "${PIP_PKGS[@]}"
fi

# ---------------------------------------------------------------- Ecos native deps
if ! ldconfig -p 2>/dev/null | grep -q 'libtbb\.so\.12'; then
    log "installing Debian libtbb12 (required by ecospy's libecosc.so)"
    apt_install libtbb12
fi
ECOS_BIN="$("$PY" -c 'import pathlib, importlib.util as u; print(pathlib.Path(u.find_spec("ecospy").origin).parent / "binaries")')"
for exe in ecos proxyfmu; do
    if [ -f "$ECOS_BIN/$exe" ] && [ ! -x "$ECOS_BIN/$exe" ]; then
        log "chmod +x $ECOS_BIN/$exe (the wheel ships it without its run bit)"
        chmod +x "$ECOS_BIN/$exe"
    fi
done

# ---------------------------------------------------------------- Java + Maestro
java_major() {
    java -version 2>&1 | sed -n 's/.*version "\([0-9]*\).*/\1/p' | head -n1
}
if ! command -v java >/dev/null 2>&1 || [ "$(java_major)" -lt 11 ]; then
    log "installing a Java runtime (Maestro needs Java >= 11)"
    apt_install openjdk-17-jre-headless
fi
if [ -s "$MAESTRO_JAR" ]; then
    log "Maestro jar present: $MAESTRO_JAR"
else
    if ! command -v mvn >/dev/null 2>&1; then
        log "installing maven (used only to fetch the Maestro jar from Maven Central)"
        apt_install maven
    fi
    mkdir -p "$ENGINES_DIR"
    # Only the single self-contained artifact: resolving maestro's transitive
    # dependencies would reach a repository that is not Maven Central.
    log "fetching org.into-cps.maestro:maestro:$MAESTRO_VERSION:jar:jar-with-dependencies"
    (cd "$ENGINES_DIR" && mvn -B -q dependency:copy \
        -Dartifact="org.into-cps.maestro:maestro:$MAESTRO_VERSION:jar:jar-with-dependencies" \
        -DoutputDirectory="$ENGINES_DIR")
fi

# ---------------------------------------------------------------- smoke checks
log "smoke checks"
"$PY" - <<'EOF'
import importlib.metadata as m
import fmpy
from fmpy.container_fmu.cli import create_container_fmu  # noqa: F401  (fmpy 0.3.32: no fmpy.fmucontainer)
from libcosimpy.CosimExecution import CosimExecution
from ecospy import EcosLib
ex = CosimExecution.from_step_size(step_size=int(1e8))
assert ex.num_slaves() == 0
print("  fmpy", fmpy.__version__, "| libcosimpy", m.version("libcosimpy"), "| ecos", EcosLib.version())
EOF
"$ECOS_BIN/ecos" --version | sed 's/^/  ecos cli /'
java -jar "$MAESTRO_JAR" --version 2>/dev/null | head -n1 | sed 's/^/  maestro /' || true
log "done. Maestro jar: $MAESTRO_JAR"
