"""robots/ -> urdf/: generation, staleness check, and that every URDF loads everywhere."""

from __future__ import annotations

import shutil

import numpy as np
import pytest
import yourdfpy
from conftest import mech

from pinleg.app import cli
from pinleg.exceptions import DescriptionError, UnknownLink, UnknownRobot
from pinleg.model import registry as robots
from pinleg.model.formats.urdf import load_urdf_text

NAMES = list(robots.BUNDLED)


def test_committed_urdfs_are_fresh():
    assert robots.generate(check=True) == []


def test_check_detects_a_stale_file(tmp_path, monkeypatch):
    """`pinleg urdf --check` exits 1 when a committed URDF differs from its xacro source."""
    copy = tmp_path / "urdf"
    shutil.copytree(robots.URDF_DIR, copy)
    monkeypatch.setattr(robots, "URDF_DIR", copy)
    (copy / "ostrich_leg.urdf").write_text((copy / "ostrich_leg.urdf").read_text() + "\n")
    assert cli.main(["urdf", "--check"]) == 1
    assert cli.main(["urdf", "ostrich_leg"]) == 0
    assert cli.main(["urdf", "--check"]) == 0


@pytest.mark.parametrize("name", NAMES)
def test_urdf_loads_in_yourdfpy(name):
    urdf = yourdfpy.URDF.load(
        str(robots.bundled(name).urdf), build_scene_graph=True, load_meshes=False
    )
    m = mech(name)
    movable = {n for n, j in urdf.joint_map.items() if j.type != "fixed"}
    assert movable == set(m.model.names[1:]) - {"root_joint"}


@pytest.mark.parametrize("name", NAMES)
def test_every_parameter_has_unit_and_source(name):
    """Each property of params.xacro carries a comment with a unit in brackets."""
    text = robots.bundled(name).params.read_text()
    for line in text.splitlines():
        if "<xacro:property" in line:
            assert "<!--" in line and "[" in line, line


def test_parameters_are_numbers():
    p = robots.parameters("ostrich_leg")
    assert p["ost_L3"] == 0.20 and p["ost_alpha0"] == pytest.approx(np.radians(-120))


def test_unknown_robot_lists_the_robots():
    import pinleg

    with pytest.raises(UnknownRobot, match="ostrich_leg"):
        pinleg.load("ostrich_leggg")


def test_malformed_xacro(tmp_path):
    import pinleg

    bad = tmp_path / "bad.urdf.xacro"
    bad.write_text('<robot name="x" xmlns:xacro="http://www.ros.org/wiki/xacro"><link name="a">')
    with pytest.raises(DescriptionError, match="bad.urdf.xacro"):
        pinleg.load(bad)
    bad.write_text(
        '<robot name="x" xmlns:xacro="http://www.ros.org/wiki/xacro">'
        '<link name="${undefined_property}"/></robot>'
    )
    with pytest.raises(DescriptionError, match="xacro failed"):
        pinleg.load(bad)


def test_loop_joint_with_unknown_link_lists_links():
    text = (
        robots.bundled("ostrich_leg")
        .urdf.read_text()
        .replace('<link2 link="link_CB"', '<link2 link="link_XX"')
    )
    with pytest.raises(UnknownLink) as info:
        load_urdf_text(text, "test")
    assert info.value.name == "link_XX" and "link_CB" in info.value.available
    assert "link_CB" in str(info.value)


def test_unknown_loop_type():
    text = (
        robots.bundled("ostrich_leg")
        .urdf.read_text()
        .replace(
            'loop_joint name="joint_B" type="revolute"', 'loop_joint name="joint_B" type="screw"'
        )
    )
    with pytest.raises(DescriptionError, match="screw"):
        load_urdf_text(text, "test")


def test_actuation_that_does_not_match_the_loops():
    """Dropping a crank's transmission leaves a free mode: the loader says so."""
    text = robots.bundled("ostrich_leg").urdf.read_text()
    start = text.index('<transmission name="crank_D_transmission"')
    end = text.index("</transmission>", start) + len("</transmission>")
    with pytest.raises(DescriptionError, match="degrees of freedom"):
        load_urdf_text(text[:start] + text[end:], "test")
