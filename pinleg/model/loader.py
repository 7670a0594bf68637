"""``pinleg.load``: one entry point for every robot source."""

from __future__ import annotations

from pathlib import Path

from pinleg.exceptions import UnknownRobot
from pinleg.model import registry as robots
from pinleg.model.formats import erd, mjcf, sdf, urdf
from pinleg.model.mechanism import Mechanism


def load(name_or_path: str | Path) -> Mechanism:
    """Load a robot as a :class:`~pinleg.model.mechanism.Mechanism`.

    Accepted: a bundled robot name (``pinleg.model.registry.BUNDLED``; its committed URDF
    is read), a path to a ``.urdf``/``.xacro`` with ``<loop_joint>`` elements, an ``.sdf``
    file (pinleg's own reader; loops from joints whose child already has a parent), an MJCF ``.xml``
    (``<equality><connect>`` loops), ``"cassie"`` (the SDF shipped in example-robot-data), or
    the name of an open-chain example-robot-data robot (``"solo12"``, ``"talos"``, ...).

    Raises:
        UnknownRobot: None of the above.
        DescriptionError: The description is malformed.
    """
    text = str(name_or_path)
    path = Path(text)
    if text in robots.BUNDLED:
        robot = robots.BUNDLED[text]
        if robot.urdf.exists():
            return urdf.load_urdf_text(robot.urdf.read_text(), str(robot.urdf), text)
        return urdf.load_urdf_text(robots.render(text), str(robot.xacro), text)
    if path.suffix in (".urdf", ".xacro"):
        return urdf.load_urdf(path)
    if path.suffix == ".sdf":
        return sdf.load_sdf(path)
    if path.suffix == ".xml":
        return mjcf.load_mjcf(path)
    if text == "cassie":
        return sdf.load_cassie()
    if erd.has_robot(text):
        return erd.load_erd(text)
    raise UnknownRobot(text, [*robots.BUNDLED, "cassie", "<example-robot-data name>"])
