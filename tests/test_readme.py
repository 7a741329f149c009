"""The README's generated sections: the built FMUs' interfaces and the scenario catalog."""
import importlib.util
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "scripts" / "update_readme.py"


def test_generated_sections_are_up_to_date():
    check = subprocess.run([sys.executable, str(SCRIPT), "--check"], capture_output=True,
                           text=True)
    assert check.returncode == 0, check.stderr


def test_the_check_names_the_stale_section():
    spec = importlib.util.spec_from_file_location("update_readme", SCRIPT)
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    text = (ROOT / "README.md").read_text()
    stale = text.replace("| `tau` | parameter | s | 0.5 |", "| `tau` | parameter | s | 0.6 |")
    assert stale != text
    generated = script.sections()
    assert script.stale_sections(text, generated) == []
    assert script.stale_sections(stale, generated) == ["interface:AttitudeController"]
