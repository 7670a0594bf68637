"""Closed form of the parallel ankle (``parallel_ankle``): actuator strokes from foot angles.

The foot turns about the ankle centre A (the origin) by ``R = R_y(pitch) R_x(roll)`` (the
pitch joint carries the roll joint). Actuator ``i`` runs from its shank point ``T_i`` to its
rod end ``B_i`` on the foot, so its length is ``l_i = |R B_i − T_i|`` and its stroke
``l_i − |B_i − T_i|`` (zero at the reference posture). Coded from the geometry alone, to be
held against pinleg's inverse kinematics through the loops.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np


def _rot_x(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _rot_y(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def foot_rotation(pitch: float, roll: float) -> np.ndarray:
    """The foot's orientation ``R_y(pitch) R_x(roll)`` [rad in, rotation matrix out]."""
    return _rot_y(pitch) @ _rot_x(roll)


def strokes(p: Mapping[str, float], pitch: float, roll: float) -> np.ndarray:
    """Actuator strokes ``(left, right)`` [m] that put the foot at ``pitch``, ``roll`` [rad].

    Args:
        p: The robot's parameters (``pinleg.model.registry.parameters("parallel_ankle")``).
        pitch: Foot pitch about y [rad].
        roll: Foot roll about x, after the pitch [rad].
    """
    rot = foot_rotation(pitch, roll)
    out = []
    for sy in (1.0, -1.0):
        top = np.array([p["pa_top_x"], sy * p["pa_top_y"], p["pa_top_z"]])
        end = np.array([p["pa_end_x"], sy * p["pa_end_y"], p["pa_end_z"]])
        out.append(np.linalg.norm(rot @ end - top) - np.linalg.norm(end - top))
    return np.array(out)
