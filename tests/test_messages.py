"""Messages that say what happened (issue 31, item 11)."""

from __future__ import annotations

import pytest
from conftest import mech

from pinleg import kinematics as kin
from pinleg.app import cli
from pinleg.exceptions import InvalidInput


def test_pinleg_urdf_does_not_claim_to_write_what_it_left_alone(capsys):
    assert cli.main(["urdf", "ostrich_leg"]) == 0  # the committed URDF is current
    out = capsys.readouterr().out
    assert "wrote" not in out and "1 URDF already up to date, left alone" in out


def test_a_mechanism_without_feet_says_so():
    m = mech("ostrich_leg")
    import dataclasses

    bare = dataclasses.replace(m, feet=())
    with pytest.raises(InvalidInput, match="has no feet: name its foot links"):
        kin.foot_position(bare, m.q0)


def test_export_says_when_it_could_not_measure_the_loops_softness(tmp_path, capsys,
                                                                    monkeypatch):
    monkeypatch.setattr("pinleg.model.formats.mjcf_writer.mujoco_available", lambda: False)
    assert cli.main(["export", "mjcf", "ostrich_leg", "-o", str(tmp_path / "o.xml")]) == 0
    assert "was not measured: it needs MuJoCo" in capsys.readouterr().out
