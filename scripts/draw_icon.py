"""Draw an FMU's icon, model.png at the FMU's root (FMI 2.0 section 2.1, shown by
importers in their block libraries) and terminalsAndIcons/icon.png of the FMI 3.0
editions, or the icons of its terminals (terminalsAndIcons/input.png, output.png: those
the iconBaseName attributes of its terminalsAndIcons.xml name, beside that file), run by
the build:

    python scripts/draw_icon.py SpacecraftPlant|AttitudeController|AttitudeLoop OUTPUT.png
    python scripts/draw_icon.py terminals TERMINALS_AND_ICONS.xml

SpacecraftPlant: the spacecraft body with its body frame and the control torque M_c
about an axis; AttitudeController: the body frame turned towards the dashed target
frame by the torque; AttitudeLoop: both inside a feedback loop. 128 x 128 pixels,
the same bytes on every build (no date or version in the file). A terminal: a triangle
pointing to the right, filled for an input (drawn on the icon's left edge), hollow for
an output (on its right edge), as Modelica draws signal connectors; 32 x 32 pixels,
transparent around it.
"""
import sys
import xml.etree.ElementTree as ElementTree
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import FancyArrowPatch, Polygon  # noqa: E402

SIZE_PIXELS, DPI = 128, 64
AXIS_COLOURS = ("#d62728", "#2ca02c", "#1f77b4")  # x, y, z
TORQUE_COLOUR = "#ff7f0e"
TERMINAL_COLOUR = "#00007f"  # terminalsAndIcons.xml's defaultConnectionColor "0 0 127"
TERMINAL_PIXELS = 32


def projected(vector):
    """An isometric view of a 3-vector onto the page."""
    x, y, z = vector
    return np.array([(x - y) * np.cos(np.radians(30)), z + (x + y) * np.sin(np.radians(30))])


def rotation_z(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def draw_body(ax, centre):
    """The spacecraft: a box and two solar panels."""
    half = np.array([0.22, 0.22, 0.22])
    faces = [[(1, -1, -1), (1, 1, -1), (1, 1, 1), (1, -1, 1)],
             [(-1, 1, -1), (1, 1, -1), (1, 1, 1), (-1, 1, 1)],
             [(-1, -1, 1), (1, -1, 1), (1, 1, 1), (-1, 1, 1)]]
    for face, shade in zip(faces, ("#b0b0b0", "#909090", "#d0d0d0")):
        corners = [centre + projected(half * np.array(c)) for c in face]
        ax.add_patch(Polygon(corners, closed=True, facecolor=shade, edgecolor="#404040", linewidth=1))
    for side in (-1, 1):
        panel = [(side * 0.25, 0, -0.12), (side * 0.75, 0, -0.12), (side * 0.75, 0, 0.12), (side * 0.25, 0, 0.12)]
        corners = [centre + projected(np.array(p)[[1, 0, 2]]) for p in panel]
        ax.add_patch(Polygon(corners, closed=True, facecolor="#3b5b92", edgecolor="#1d2d49", linewidth=1))


def draw_frame(ax, centre, rotation, length=0.62, dashed=False):
    for axis, colour in zip(np.eye(3), AXIS_COLOURS):
        tip = centre + projected(length * rotation @ axis)
        ax.add_patch(FancyArrowPatch(centre, tip, arrowstyle="-|>", mutation_scale=10, color=colour,
                                     linewidth=2.2, linestyle="--" if dashed else "-", alpha=0.6 if dashed else 1))


def draw_torque(ax, centre, radius=0.42):
    """A curved arrow about the body's z axis: the control torque M_c."""
    angles = np.radians(np.linspace(200, 480, 60))
    points = np.array([centre + projected((radius * np.cos(a), radius * np.sin(a), 0.5)) for a in angles])
    ax.plot(points[:-2, 0], points[:-2, 1], color=TORQUE_COLOUR, linewidth=3, solid_capstyle="round")
    ax.add_patch(FancyArrowPatch(points[-4], points[-1], arrowstyle="-|>", mutation_scale=16, color=TORQUE_COLOUR,
                                 linewidth=3))


def draw_loop(ax):
    """A feedback loop around the picture."""
    angles = np.radians(np.linspace(110, 430, 80))
    ax.plot(0.95 * np.cos(angles), 0.95 * np.sin(angles), color="#7f7f7f", linewidth=2.5)
    end = np.radians(430)
    ax.add_patch(FancyArrowPatch((0.95 * np.cos(end - 0.15), 0.95 * np.sin(end - 0.15)),
                                 (0.95 * np.cos(end), 0.95 * np.sin(end)), arrowstyle="-|>", mutation_scale=14,
                                 color="#7f7f7f", linewidth=2.5))


def draw_icon(model, output):
    figure = plt.figure(figsize=(SIZE_PIXELS / DPI, SIZE_PIXELS / DPI), dpi=DPI)
    ax = figure.add_axes((0, 0, 1, 1))
    ax.set_xlim(-1.05, 1.05)
    ax.set_ylim(-1.05, 1.05)
    ax.set_aspect("equal")
    ax.axis("off")
    centre = np.array([0.0, -0.12])
    if model == "SpacecraftPlant":
        draw_body(ax, centre)
        draw_frame(ax, centre, np.eye(3))
        draw_torque(ax, centre)
    elif model == "AttitudeController":
        draw_frame(ax, centre, rotation_z(np.radians(35)), length=0.75, dashed=True)
        draw_frame(ax, centre, np.eye(3), length=0.75)
        draw_torque(ax, centre, radius=0.5)
    elif model == "AttitudeLoop":
        draw_loop(ax)
        draw_body(ax, centre * 0.5)
        draw_frame(ax, centre * 0.5, np.eye(3), length=0.55)
        draw_torque(ax, centre * 0.5, radius=0.38)
    else:
        raise SystemExit(f"unknown model {model!r}: SpacecraftPlant, AttitudeController or AttitudeLoop")
    figure.savefig(output, dpi=DPI, facecolor="white", metadata={"Software": None})
    plt.close(figure)


def draw_terminal(kind, output):
    figure = plt.figure(figsize=(TERMINAL_PIXELS / DPI, TERMINAL_PIXELS / DPI), dpi=DPI)
    ax = figure.add_axes((0, 0, 1, 1))
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.axis("off")
    ax.add_patch(Polygon([(0.05, 0.05), (0.95, 0.5), (0.05, 0.95)], closed=True, linewidth=2,
                         edgecolor=TERMINAL_COLOUR, facecolor=TERMINAL_COLOUR if kind == "input" else "white"))
    figure.savefig(output, dpi=DPI, transparent=True, metadata={"Software": None})
    plt.close(figure)


def draw_terminals(terminals_and_icons):
    """The icon of every iconBaseName the file names, beside it."""
    path = Path(terminals_and_icons)
    names = {element.get("iconBaseName") for element in ElementTree.parse(path).iter("TerminalGraphicalRepresentation")}
    for name in sorted(names):
        if name not in ("input", "output"):
            raise SystemExit(f"{path}: iconBaseName {name!r} is neither input nor output")
        draw_terminal(name, path.parent / f"{name}.png")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    if sys.argv[1] == "terminals":
        draw_terminals(sys.argv[2])
    else:
        draw_icon(sys.argv[1], sys.argv[2])
