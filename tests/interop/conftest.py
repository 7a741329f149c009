"""tests/interop: makes interop_common importable under any pytest import mode and
prints, at the end of the run, the co-simulation ordering each engine was found to use."""

import sys
from pathlib import Path

import pytest

HERE = str(Path(__file__).resolve().parent)
if HERE not in sys.path:
    sys.path.insert(0, HERE)


def pytest_terminal_summary(terminalreporter):
    import interop_common as ic
    if ic.ORDERINGS_FOUND:
        terminalreporter.section("interop: closed-loop ordering per engine")
        for engine, (matched, errors) in sorted(ic.ORDERINGS_FOUND.items()):
            detail = ", ".join(f"{o} {e[0]:.1e}" for o, e in errors.items())
            terminalreporter.write_line(f"{engine:16s} {'/'.join(matched) or 'none'}   (max differences: {detail})")


@pytest.fixture(scope="session")
def archives(tmp_path_factory):
    """{scenario: its .ssp as `attitude-fmu export` writes it}, for every shipped scenario."""
    import interop_common as ic
    from orchestration.export import export
    from orchestration.scenario import scenario_names
    ic.fmu(ic.PLANT)   # skips when the FMUs are not built
    out = tmp_path_factory.mktemp("ssp")
    return {name: export(name, "ssp", out) for name in scenario_names()}
