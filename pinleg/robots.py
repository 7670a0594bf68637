"""The bundled robots: xacro sources in ``robots/`` and the URDFs generated from them in ``urdf/``.

``generate()`` (the ``pinleg urdf`` command) regenerates ``urdf/<name>.urdf`` from
``robots/<dir>/<name>.urdf.xacro``; ``generate(check=True)`` (``pinleg urdf --check``) only
reports the files that are stale. ``parameters(name)`` evaluates a robot's ``params.xacro`` so
the closed-form references in :mod:`pinleg.references` use the very numbers of the URDF.
"""

from __future__ import annotations

import ast
import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

from pinleg.exceptions import DescriptionError, UnknownRobot

#: Repository root (pinleg is installed in editable mode from it).
ROOT = Path(__file__).resolve().parent.parent
ROBOTS_DIR = ROOT / "robots"
URDF_DIR = ROOT / "urdf"
XACRO_NS = "http://www.ros.org/wiki/xacro"


@dataclass(frozen=True)
class BundledRobot:
    """A robot shipped with pinleg.

    Attributes:
        name: Robot name (``pinleg.load(name)``).
        xacro: Path of the xacro source.
        params: Path of its ``params.xacro`` (parameters with units and sources).
        seed: The seed paper it comes from.
        summary: One line saying what it is.
        mappings: xacro arguments that select a variant.
    """

    name: str
    xacro: Path
    params: Path
    seed: str
    summary: str
    mappings: tuple[tuple[str, str], ...] = ()

    @property
    def urdf(self) -> Path:
        """Path of the generated URDF."""
        return URDF_DIR / f"{self.name}.urdf"


def _robot(
    name: str, folder: str, seed: str, summary: str, params: str | None = None, **mappings: str
) -> BundledRobot:
    d = ROBOTS_DIR / folder
    return BundledRobot(
        name,
        d / f"{folder}.urdf.xacro",
        ROBOTS_DIR / (params or folder) / "params.xacro",
        seed,
        summary,
        tuple(mappings.items()),
    )


_ALL = (
    _robot(
        "hybrid_quadruped_leg",
        "hybrid_quadruped_leg",
        "000",
        "five-bar + dual-rhombus pantograph + lateral four-bar, 3 hydraulic cylinders",
    ),
    _robot(
        "hybrid_quadruped",
        "hybrid_quadruped",
        "000",
        "quadruped with four hybrid_quadruped_leg legs on a fixed body",
        params="hybrid_quadruped_leg",
    ),
    _robot(
        "demirel_leg",
        "demirel_leg",
        "001",
        "(UU-(4-SS))-P hybrid leg: cable parallelograms, translational foot",
    ),
    _robot("ostrich_leg", "ostrich_leg", "002", "planar five-bar leg with a wheel at the foot"),
    _robot(
        "ostrich",
        "ostrich",
        "002",
        "wheel-legged biped with two five-bar legs",
        params="ostrich_leg",
    ),
    _robot(
        "three_link_biped",
        "three_link_biped",
        "003",
        "planar biped, stance foot pinned: stance leg, swing leg, torso",
        base="pinned",
    ),
    _robot(
        "three_link_biped_floating",
        "three_link_biped",
        "003",
        "planar biped on a planar floating base at the hip",
        base="floating",
    ),
    _robot(
        "sea_hopper",
        "sea_hopper",
        "004",
        "planar SEA hopper in normalised units (m0 = l0 = g = 1)",
        units="normalised",
    ),
    _robot(
        "sea_hopper_si",
        "sea_hopper",
        "004",
        "planar SEA hopper, SI prototype: 5 kg, 0.4 m leg",
        units="si",
    ),
)
BUNDLED: dict[str, BundledRobot] = {r.name: r for r in _ALL if r.xacro.exists()}


def bundled(name: str) -> BundledRobot:
    """The bundled robot of that name.

    Raises:
        UnknownRobot: No bundled robot has that name (the message lists them).
    """
    if name not in BUNDLED:
        raise UnknownRobot(name, BUNDLED)
    return BUNDLED[name]


def render(name: str) -> str:
    """Run xacro on a bundled robot and return its URDF text."""
    from pinleg.formats.urdf import xacro_to_urdf

    robot = bundled(name)
    text = xacro_to_urdf(robot.xacro, dict(robot.mappings))
    # xacro writes the source path in a banner; keep it relative so output is machine-independent.
    return text.replace(str(ROOT) + "/", "")


def generate(names: list[str] | None = None, check: bool = False) -> list[str]:
    """Regenerate ``urdf/<name>.urdf`` from ``robots/``, or (``check``) list the stale ones.

    Args:
        names: Robots to process (default: all bundled robots).
        check: Write nothing; return the names whose committed URDF differs from the source.

    Returns:
        With ``check``, the stale robots; otherwise the robots written.
    """
    names = list(BUNDLED) if names is None else names
    out = []
    URDF_DIR.mkdir(exist_ok=True)
    for name in names:
        text = render(name)
        path = bundled(name).urdf
        current = path.read_text() if path.exists() else None
        if current != text:
            out.append(name)
            if not check:
                path.write_text(text)
        elif not check:
            out.append(name)
    return out


_MATH = {k: getattr(math, k) for k in dir(math) if not k.startswith("_")}
_MATH.update(abs=abs, min=min, max=max, float=float, int=int)


def _eval(expr: str, env: dict[str, float], source: str) -> float:
    text = expr.strip()
    if text.startswith("${") and text.endswith("}"):
        text = text[2:-1]
    try:
        tree = ast.parse(text, mode="eval")
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute | ast.Lambda | ast.Subscript):
                raise ValueError(f"unsupported expression {expr!r}")
        value = eval(compile(tree, source, "eval"), {"__builtins__": {}}, {**_MATH, **env})
        return float(value)
    except Exception as err:
        raise DescriptionError(source, f"cannot evaluate property value {expr!r}: {err}") from err


def parameters(name: str) -> dict[str, float]:
    """Numeric properties of a bundled robot's ``params.xacro`` (units as that file states).

    ``$(arg ...)`` takes the robot's variant mappings (for example ``units:=si``).

    Raises:
        DescriptionError: The file is malformed or a value is not a number.
    """
    robot = bundled(name)
    path = robot.params
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError) as err:
        raise DescriptionError(str(path), f"cannot read parameters: {err}") from err
    args = {el.get("name", ""): el.get("default", "") for el in root.iter(f"{{{XACRO_NS}}}arg")}
    args.update(dict(robot.mappings))
    env: dict[str, float] = {}
    for el in root.iter(f"{{{XACRO_NS}}}property"):
        value = el.get("value", "")
        for arg, text in args.items():
            value = value.replace(f"$(arg {arg})", text)
        env[el.get("name", "")] = _eval(value, env, str(path))
    return env
