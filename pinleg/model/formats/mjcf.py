"""MJCF with ``<equality><connect>`` loop closures -> :class:`~pinleg.model.mechanism.Mechanism`.

Pinocchio reads the MJCF and returns each ``connect`` as a ``PointAnchorConstraintModel``; it is
converted to a rigid 3D point constraint and then to a pinleg loop closure (``spherical``; a
revolute closure of a planar loop is also a point constraint). Actuated joints are the
``<actuator><motor joint>`` (or ``position``/``general``) entries; feet are sites or bodies whose
name ends in ``foot``.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin

from pinleg.exceptions import DescriptionError
from pinleg.model.closures import LoopClosure
from pinleg.model.mechanism import Mechanism, build_mechanism


def load_mjcf(path: str | Path) -> Mechanism:
    """Load an MJCF file with its loop closures.

    Raises:
        DescriptionError: Malformed file, or Pinocchio could not read it.
    """
    path = Path(path)
    if not path.is_file():
        raise DescriptionError(str(path), "no such file")
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as err:
        raise DescriptionError(str(path), f"malformed XML: {err}") from err
    try:
        model, constraints, frame_anchors = pin.buildModelAndConstraintsFromMJCF(str(path))
    except Exception as err:  # Pinocchio raises ValueError/RuntimeError
        raise DescriptionError(str(path), f"Pinocchio could not read the MJCF: {err}") from err

    if len(frame_anchors):
        raise DescriptionError(str(path), "<equality><weld> constraints are not supported yet")
    closures = []
    for k, c in enumerate(constraints):
        rc = pin.convertToRigidConstraintModel(model, c)
        name = rc.name or f"connect{k}"
        closures.append(
            LoopClosure(
                name=name,
                kind="spherical",
                link1=model.names[rc.joint1_id],
                link2=model.names[rc.joint2_id],
                joint1=int(rc.joint1_id),
                joint2=int(rc.joint2_id),
                placement1=pin.SE3(rc.joint1_placement),
                placement2=pin.SE3(rc.joint2_placement),
                axis=np.zeros(3),
            )
        )
    actuators: list[str] = []
    act = root.find("actuator")
    if act is not None:
        actuators = [joint for el in act if (joint := el.get("joint"))]
    feet = [
        f.name
        for f in model.frames
        if f.name.lower().endswith("foot") and f.type != pin.FrameType.JOINT
    ]
    return build_mechanism(
        name=root.get("model", path.stem),
        source=str(path),
        model=model,
        closures=closures,
        actuators=actuators,
        actuator_joints=actuators,
        feet=feet,
    )
