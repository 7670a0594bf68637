"""The bundled robots: xacro sources in ``robots/`` and the URDFs generated from them in ``urdf/``.

Each ``robots/<folder>/robot.toml`` names the robots built from that folder (a folder may
build variants through xacro arguments), the paper each comes from (its number in
docs/references.md), and the defaults pinleg's gait tools use for it (stance height and force, foot
order): robot-specific numbers live with the robot, not in the general layers.

``generate()`` (the ``pinleg urdf`` command) regenerates ``urdf/<name>.urdf`` from
``robots/<folder>/<folder>.urdf.xacro``; ``generate(check=True)`` (``pinleg urdf --check``)
only reports the files that are stale. ``parameters(name)`` evaluates a robot's
``params.xacro`` so the closed-form references in :mod:`pinleg.references` use the very
numbers of the URDF.

Where the data is: in a source checkout (or an editable install) ``robots/`` and ``urdf/``
are the repository's top-level folders; a built wheel carries them as ``pinleg/_data/``.
A missing folder or file is an error (:class:`~pinleg.exceptions.MissingData`), never a
robot silently left out.
"""

from __future__ import annotations

import ast
import dataclasses
import math
import tomllib
import xml.etree.ElementTree as ET
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

from pinleg.exceptions import DescriptionError, MissingData, UnknownRobot
from pinleg.model import closures as _closures
from pinleg.model.formats.sdf import load_sdf
from pinleg.model.formats.urdf import xacro_to_urdf
from pinleg.model.mechanism import Mechanism

_PACKAGE = Path(__file__).resolve().parent.parent
_SOURCE_TREE = _PACKAGE.parent


def _data_root() -> Path:
    """The folder holding ``robots/`` and ``urdf/``: the source tree, else the wheel's data."""
    if (_SOURCE_TREE / "robots").is_dir() and (_SOURCE_TREE / "pyproject.toml").is_file():
        return _SOURCE_TREE
    return _PACKAGE / "_data"


#: Folder that holds ``robots/`` and ``urdf/``.
ROOT = _data_root()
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
        seed: The number of the paper it comes from (docs/references.md).
        summary: One line saying what it is.
        mappings: xacro arguments that select a variant.
        gait: Defaults of the gait tools for this robot (``stance_height`` [m],
            ``stance_force`` [N], ``feet`` in front-left, front-right, hind-left, hind-right
            order), as its ``robot.toml`` states them; empty when it states none.
        relabel: The leg relabelling after an impact of a walker (``joints`` and ``matrix``
            for :func:`pinleg.dynamics.linear_relabel`); empty when it has none.
    """

    name: str
    xacro: Path
    params: Path
    seed: str
    summary: str
    mappings: tuple[tuple[str, str], ...] = ()
    gait: Mapping[str, Any] = field(default_factory=dict)
    relabel: Mapping[str, Any] = field(default_factory=dict)

    @property
    def urdf(self) -> Path:
        """Path of the generated URDF."""
        return URDF_DIR / f"{self.name}.urdf"


def _read_folder(folder: Path) -> list[BundledRobot]:
    path = folder / "robot.toml"
    try:
        spec = tomllib.loads(path.read_text())
    except (OSError, tomllib.TOMLDecodeError) as err:
        raise DescriptionError(str(path), f"cannot read the robot list: {err}") from err
    out = []
    for entry in spec.get("robot", []):
        robot = BundledRobot(
            name=entry["name"],
            xacro=folder / f"{folder.name}.urdf.xacro",
            params=ROBOTS_DIR / entry.get("params", folder.name) / "params.xacro",
            seed=entry["seed"],
            summary=entry["summary"],
            mappings=tuple((k, str(v)) for k, v in entry.get("mappings", {}).items()),
            gait=dict(entry.get("gait", {})),
            relabel=dict(entry.get("relabel", {})),
        )
        for what in (robot.xacro, robot.params):
            if not what.is_file():
                raise MissingData(robot.name, what)
        out.append(robot)
    return out


def _discover() -> dict[str, BundledRobot]:
    if not ROBOTS_DIR.is_dir():
        raise MissingData("the bundled robots", ROBOTS_DIR)
    robots: dict[str, BundledRobot] = {}
    for folder in sorted(ROBOTS_DIR.iterdir()):
        if (folder / "robot.toml").is_file():
            robots.update((r.name, r) for r in _read_folder(folder))
    return dict(sorted(robots.items(), key=lambda kv: (kv[1].seed, kv[0])))


_BUNDLED: dict[str, BundledRobot] | None = None


def bundled_robots() -> dict[str, BundledRobot]:
    """Every bundled robot by name, in the order of their papers (from ``robots/*/robot.toml``).

    Raises:
        MissingData: ``robots/`` or a file a ``robot.toml`` names is missing.
    """
    global _BUNDLED
    if _BUNDLED is None:
        _BUNDLED = _discover()
    return _BUNDLED


def __getattr__(name: str) -> Any:
    """``BUNDLED``: :func:`bundled_robots`, read on first use."""
    if name == "BUNDLED":
        return bundled_robots()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def bundled(name: str) -> BundledRobot:
    """The bundled robot of that name.

    Raises:
        UnknownRobot: No bundled robot has that name (the message lists them).
        MissingData: The robot data is not installed.
    """
    robots = bundled_robots()
    if name not in robots:
        raise UnknownRobot(name, robots)
    return robots[name]


def render(name: str, xacro_args: Mapping[str, str] | None = None) -> str:
    """Run xacro on a bundled robot and return its URDF text.

    ``xacro_args`` are added to (and override) the robot's own variant arguments.
    """
    robot = bundled(name)
    text = xacro_to_urdf(robot.xacro, {**dict(robot.mappings), **dict(xacro_args or {})})
    # xacro writes the source path in a banner; keep it relative so output is machine-independent.
    return text.replace(str(ROOT) + "/", "")


def generate(names: list[str] | None = None, check: bool = False) -> list[str]:
    """Regenerate ``urdf/<name>.urdf`` from ``robots/``, or (``check``) list the stale ones.

    Args:
        names: Robots to process (default: all bundled robots).
        check: Write nothing; return the names whose committed URDF differs from the source.

    Returns:
        With ``check``, the stale robots; otherwise the robots written (a URDF already equal
        to its source is left alone and not listed).
    """
    names = list(bundled_robots()) if names is None else names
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


# -- Cassie, from example-robot-data's SDF --------------------------------------------------


def cassie_path() -> Path:
    """Path of ``cassie.sdf`` shipped inside example-robot-data."""
    import example_robot_data

    base = Path(example_robot_data.getModelPath("cassie_description/robots/cassie.sdf"))
    path = (base / "cassie_description" / "robots" / "cassie.sdf").resolve()
    if not path.is_file():
        raise DescriptionError(str(path), "cassie.sdf not found in example-robot-data")
    return path


#: Loop-residual tolerance [m] of Cassie's assembly (its knee-spring loop is nearly degenerate).
CASSIE_ASSEMBLY_TOL = 1e-10
#: Cassie's NearSingular threshold (its knee-spring loop is near-degenerate by design).
CASSIE_COND_WARN = 1e8


#: How :func:`load_cassie` reads the joints of ``cassie.sdf`` whose loops lock its springs.
CASSIE_JOINTS = {
    f"{side}-{joint}": kind
    for side in ("left", "right")
    for joint, kind in (
        ("shin-spring-joint", "drop"),  # the leaf spring's slide on the shin
        ("knee-spring-joint", "fixed"),  # the leaf spring's mount on the knee
        ("achilles-spring-joint", "ball"),  # the achilles rod's heel end
    )
}
#: Cassie's compliant coordinates: the knee (shin) and heel leaf springs.
CASSIE_SPRINGS = tuple(
    f"{side}-{joint}"
    for side in ("left", "right")
    for joint in ("knee-shin-joint", "tarsus-spring-joint")
)


#: The sole of each Cassie foot: the ends of the foot link's collision cylinder's axis in
#: ``cassie.sdf`` (centre ``(0.01, 0.045, 0)``, axis ``(cos 0.695, −sin 0.695, 0)``, length
#: 0.18 m), in the foot frame [m]; the toe is the end forward when the foot is flat.
CASSIE_SOLE = {
    end: tuple(
        float(c + s * 0.09 * d)
        for c, d in zip((0.01, 0.045, 0.0), (math.cos(0.695), -math.sin(0.695), 0.0), strict=True)
    )
    for end, s in (("toe", -1.0), ("heel", 1.0))
}
#: Cassie's motor torque limits at its output joints [N·m]: gear × control range of MuJoCo
#: Menagerie's ``agility_cassie`` (hip roll and yaw 25 × 4.5, hip pitch and knee 16 × 12.2,
#: foot 50 × 0.9); ``cassie.sdf`` gives every joint a 10000 placeholder.
CASSIE_TORQUE_LIMITS = {
    "roll-op": 112.5,
    "yaw-op": 112.5,
    "pitch-op": 195.2,
    "knee-op": 195.2,
    "foot-op": 45.0,
}


def load_cassie(
    springs: bool = True,
    root: pin.JointModel | None = None,
    *,
    torque_limits: bool = False,
    sole: bool = False,
) -> Mechanism:
    """Cassie from the SDF in example-robot-data: gearbox motors, achilles and plantar loops.

    Read literally (``springs=False``), ``cassie.sdf``'s loops lock both leaf springs: the knee
    spring's link is mounted on the knee by a revolute joint and slides on the shin by a
    prismatic one, a revolute-prismatic-revolute triangle that is rigid (its Jacobian's
    singular values about 1 and 1e-6: degenerate only to rounding), and the achilles rod has
    a revolute joint at the heel spring, whose three closure rows then fix the heel spring to
    the knee motor. Read as the machine is built (the default, :data:`CASSIE_JOINTS`, as
    MuJoCo Menagerie's Cassie model has it): the leaf spring's link is fixed on the knee
    (its slide dropped) and the achilles rod has a ball at each end. Each leg then has its
    five motors, the two springs (:data:`CASSIE_SPRINGS`, 1500 and 1250 N·m/rad) and the
    achilles rod's spin about its own axis as free passive coordinates.

    The SDF's zero pose has the foot motors outside their joint limits; the reference posture
    ``q0`` is re-assembled with every motor clipped into its limits. Cassie's assembly
    tolerance is 1e-10 m instead of :data:`~pinleg.model.mechanism.ASSEMBLY_TOL`: the literal
    knee-spring loop limits the residual that Gauss-Newton reaches when other loops pull on
    the shin, and the achilles loop is the least well-conditioned of the machine reading.

    Args:
        springs: Read the springs' loops as the machine is built (default) or literally.
        root: The pelvis's joint (default a free flyer; ``pin.JointModelPZ()`` guides it
            vertically, as a drop-test rail does).
        torque_limits: Bound the motors by :data:`CASSIE_TORQUE_LIMITS` (the real machine's)
            instead of the SDF's placeholders.
        sole: Add each foot's sole ends as feet ``left-toe``, ``left-heel``, ``right-toe``,
            ``right-heel`` (:data:`CASSIE_SOLE`; :meth:`Mechanism.with_feet`): a phase that
            holds both ends of a foot holds its line contact.
    """
    tol = CASSIE_ASSEMBLY_TOL
    # cassie.sdf's foot links have principal moments that no rigid body has (I1 + I2 < I3):
    # kept with a warning, as the file's data
    raw = load_sdf(
        cassie_path(),
        name="cassie",
        implausible_inertia="warn",
        free_flyer=True if root is None else root,
        joint_types=CASSIE_JOINTS if springs else None,
        free=CASSIE_SPRINGS if springs else (),
        choose_free=True if springs else None,
    )
    # the same loop's dependent block has a condition number of 1e6-1e7 at every pose: not a
    # singular pose, the knee spring's geometry; results warn only a decade above it
    mech = dataclasses.replace(raw, assembly_tol=tol, cond_warn=CASSIE_COND_WARN)
    lo, hi = mech.actuator_limits
    q = mech.q0.copy()
    q[mech.actuated_q] = np.clip(q[mech.actuated_q], lo, hi)
    res = _closures.close(mech.model, mech.data, mech.closures, q, mech.dependent_v, tol)
    if not res.converged:
        raise DescriptionError(
            mech.source, f"the loops do not close at the clipped cranks ({res.norm:.3e} m)"
        )
    mech = dataclasses.replace(mech, q0=res.q)
    if torque_limits:
        mech = dataclasses.replace(mech, model=mech.model.copy())
        for side in ("left", "right"):
            for joint, limit in CASSIE_TORQUE_LIMITS.items():
                jm = mech.model.joints[mech.model.getJointId(f"{side}-{joint}")]
                mech.model.effortLimit[jm.idx_v] = limit
    if sole:
        mech = mech.with_feet(
            {
                f"{side}-{end}": (f"{side}-foot", xyz)
                for side in ("left", "right")
                for end, xyz in CASSIE_SOLE.items()
            }
        )
    return mech
