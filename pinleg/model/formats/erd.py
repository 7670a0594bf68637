"""Open-chain robots from example-robot-data, by name (``pinleg.load("solo12")``)."""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import example_robot_data
import pinocchio as pin

from pinleg.exceptions import DescriptionError
from pinleg.model.mechanism import Mechanism, build_mechanism


def has_robot(name: str) -> bool:
    """Whether example-robot-data knows a robot of that name."""
    try:
        from example_robot_data.robots_loader import ROBOTS
    except ImportError:  # pragma: no cover - a declared dependency
        return False
    return name in ROBOTS and name != "cassie"


#: Contact frames of robots whose foot links the name rule below does not find.
KNOWN_FEET: dict[str, tuple[str, ...]] = {
    "talos": ("left_sole_link", "right_sole_link"),
    "talos_full": ("left_sole_link", "right_sole_link"),
    "talos_legs": ("left_sole_link", "right_sole_link"),
}


def load_erd(name: str, feet: Sequence[str] | None = None) -> Mechanism:
    """Load an example-robot-data robot: no loops, every non-root joint actuated.

    Feet, unless ``feet`` names them: :data:`KNOWN_FEET` for robots listed there, else the
    link (body) frames whose name ends in ``foot`` (any case), as in Solo, ANYmal, Go1.

    Raises:
        DescriptionError: The loader failed.
        UnknownName: A foot in ``feet`` that the model does not have.
    """
    try:
        wrapper = example_robot_data.load(name)
    except Exception as err:  # the loaders raise assorted errors
        raise DescriptionError(f"example-robot-data:{name}", f"loader failed: {err}") from err
    model = wrapper.model
    joints = [
        n
        for n, j in zip(model.names[1:], model.joints[1:], strict=True)
        if j.nq == 1 and j.nv == 1 and not j.shortname().startswith("JointModelFreeFlyer")
    ]
    if feet is None:
        feet = KNOWN_FEET.get(name) or [
            f.name
            for f in model.frames
            if f.name.lower().endswith("foot") and f.type == pin.FrameType.BODY
        ]
    q0 = wrapper.q0 if getattr(wrapper, "q0", None) is not None else pin.neutral(model)

    mech = build_mechanism(
        name=name,
        source=f"example-robot-data:{name}",
        model=model,
        closures=(),
        actuators=joints,
        actuator_joints=joints,
        feet=feet,
        q_guess=q0,
    )
    return dataclasses.replace(mech, visual_model=wrapper.visual_model)
