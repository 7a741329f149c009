"""Write the generated sections of README.md: each FMU's interface table, from its
modelDescription.xml, and the scenario catalog, from the scenarios' own READMEs.

    python scripts/update_readme.py          # rewrite the sections in README.md
    python scripts/update_readme.py --check  # exit 1 when README.md is out of date

A section stands between the markers <!-- NAME --> and <!-- /NAME -->, NAME being
interface:MODEL or scenarios."""
import argparse
import re
import sys
from pathlib import Path

import fmpy

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from orchestration.fmus import MODELS, fmu_path  # noqa: E402
from orchestration.scenario import SCENARIOS_DIR, scenario_names  # noqa: E402

README = Path(__file__).resolve().parents[1] / "README.md"


def grouped_name(name):
    """"M_c[2]" -> ("M_c", "2"); "J[1,2]" -> ("J", "1,2"); "der(omega[2])" -> ("der(omega)", "2");
    "tau" -> ("tau", None)"""
    match = re.fullmatch(r"der\((.+)\[([\d,]+)\]\)", name)
    if match:
        return f"der({match.group(1)})", match.group(2)
    match = re.fullmatch(r"(.+)\[([\d,]+)\]", name)
    return (match.group(1), match.group(2)) if match else (name, None)


def shown_name(base, first, last):
    """The name of a group of scalars: "M_c[1..3]", "J[1,1..3,3]", "der(omega[1..3])"."""
    if first is None:
        return base
    inner = base[4:-1] if base.startswith("der(") else base
    text = f"{inner}[{first}..{last}]"
    return f"der({text})" if base.startswith("der(") else text


def type_text(variable, description):
    if variable.type == "Enumeration":
        items = next(t for t in description.typeDefinitions if t.name == variable.declaredType.name).items
        return ", ".join(f"{item.name} ({item.value})" for item in items)
    if variable.type == "Real":
        unit = variable.unit or ""
        return unit + (f" (display {variable.displayUnit})" if variable.displayUnit else "")
    return variable.type


def start_text(values):
    if any(value is None for value in values):
        return ""
    return ", ".join(values) if len(set(values)) > 1 else values[0]


def interface_table(model):
    description = fmpy.read_model_description(str(fmu_path(model)))
    rows = {}
    for v in description.modelVariables:
        base, index = grouped_name(v.name)
        row = rows.setdefault(base, {"indices": [], "variable": v, "starts": []})
        row["indices"].append(index)
        row["starts"].append(v.start)
    lines = ["| name | causality | unit / type | start | description |", "|---|---|---|---|---|"]
    for base, row in rows.items():
        v, indices = row["variable"], row["indices"]
        shown = base if len(indices) == 1 and indices[0] is None else shown_name(base, indices[0], indices[-1])
        lines.append(f"| `{shown}` | {v.causality} | {type_text(v, description)} | "
                     f"{start_text(row['starts'])} | {(v.description or '').replace('|', chr(92) + '|')} |")
    return "\n".join(lines)


def scenario_catalog():
    """Every scenario's README, its headings moved three levels down."""
    sections = []
    for name in scenario_names():
        text = (SCENARIOS_DIR / name / "README.md").read_text().strip()
        sections.append(re.sub(r"^(#+) ", lambda m: "#" * (len(m.group(1)) + 3) + " ", text, flags=re.M))
    return "\n\n".join(sections)


def replace_section(text, name, content):
    pattern = re.compile(rf"(<!-- {name} -->\n)(?:.*?\n)?(<!-- /{name} -->)", re.S)
    if not pattern.search(text):
        raise SystemExit(f"README.md has no markers <!-- {name} --> and <!-- /{name} -->")
    return pattern.sub(lambda m: m.group(1) + content + "\n" + m.group(2), text)


def updated_readme(text):
    for model in MODELS:
        text = replace_section(text, f"interface:{model}", interface_table(model))
    return replace_section(text, "scenarios", scenario_catalog())


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="only check that README.md is up to date")
    args = parser.parse_args()
    text = README.read_text()
    new = updated_readme(text)
    if args.check:
        sys.exit(0 if new == text else 1)
    README.write_text(new)


if __name__ == "__main__":
    main()
