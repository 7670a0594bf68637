"""Seed closed forms, coded independently, against the Pinocchio path."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import mech
from helpers import sample_actuators

from pinleg import kinematics as kin
from pinleg.references import fivebar
from pinleg.robots import parameters


@pytest.mark.parametrize("name", ["ostrich_leg", "ostrich"])
def test_fivebar_forward_kinematics(name, rng):
    """Seed 002 FK (θ = 2 atan(...)) equals Pinocchio's foot E to 1e-9 m over the workspace."""
    m = mech(name)
    p = parameters("ostrich_leg")
    fb = fivebar.from_params(p)
    prefix = "left_" if name == "ostrich" else ""
    io = m.actuator_index(f"{prefix}crank_O")
    idd = m.actuator_index(f"{prefix}crank_D")
    foot = f"{prefix}foot_E"
    hip = np.array([0.0, p["ost_hip_width"] / 2 if prefix else 0.0, 0.0])
    worst = 0.0
    for q in sample_actuators(m, rng, 200, spread=0.5):
        qa = q[m.actuated_q]
        e = fivebar.forward(fb, p["ost_alpha0"] + qa[io], p["ost_beta0"] + qa[idd], branch=-1)
        pe = kin.foot_position(m, q, foot) - hip
        worst = max(worst, abs(pe[0] - e[0]), abs(pe[2] - e[1]), abs(pe[1]))
    assert worst <= 1e-9


def test_fivebar_inverse_kinematics_both_branches(rng):
    """Seed 002 IK: the (−, +) branch is pinleg's; all four branches reproduce the foot."""
    m = mech("ostrich_leg")
    p = parameters("ostrich_leg")
    fb = fivebar.from_params(p)
    for q in sample_actuators(m, rng, 200, spread=0.5):
        x, _, z = kin.foot_position(m, q)
        a, b = fivebar.inverse(fb, x, z, -1, +1)
        qa = q[m.actuated_q]
        assert abs(np.angle(np.exp(1j * (a - p["ost_alpha0"] - qa[0])))) <= 1e-9
        assert abs(np.angle(np.exp(1j * (b - p["ost_beta0"] - qa[1])))) <= 1e-9
        for sa in (-1, 1):
            for sb in (-1, 1):
                a, b = fivebar.inverse(fb, x, z, sa, sb)
                # each branch closes the chain through E: check with the FK of both B branches
                reached = [fivebar.forward(fb, a, b, br) for br in (-1, 1)]
                assert min(np.linalg.norm(r - [x, z]) for r in reached) <= 1e-9


def test_fivebar_inverse_outside_workspace():
    fb = fivebar.from_params(parameters("ostrich_leg"))
    with pytest.raises(ValueError, match="no real solution"):
        fivebar.inverse(fb, 0.0, -1.0, -1, 1)
