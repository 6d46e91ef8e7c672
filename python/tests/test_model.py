"""load_model and the read-only Model."""

import warnings

import numpy as np
import pytest

import kinsweep
from conftest import DATA, PANDA_SRDF, PANDA_URDF


def test_panda_with_srdf(panda):
    assert panda.name == "panda"
    assert panda.root == "panda_link0"
    assert [name for name, _ in panda.inputs][:7] == [f"panda_joint{i}" for i in range(1, 8)]
    assert all(kind == "one_dof" for _, kind in panda.inputs)
    assert "panda_link7" in panda.links and set(panda.links) <= set(panda.frames)
    assert "panda_joint4" in panda.joints
    assert len(panda.bodies) == 17
    lo, hi = panda.limits["panda_joint4"]
    assert lo < hi < 0
    assert panda.safety_distance >= 0
    for a, b, frame in panda.pairs:
        assert a in panda.bodies and b in panda.bodies and frame in panda.frames
    # The SRDF disables pairs: fewer than without it.
    bare = kinsweep.load_model(str(PANDA_URDF))
    assert 0 < len(panda.pairs) < len(bare.pairs)
    assert "17 bodies" in repr(panda)


def test_body_shape(panda):
    body = panda.body("panda_link3")
    assert body["link"] == "panda_link3"
    assert body["points"].ndim == 2 and body["points"].shape[1] == 3 and body["points"].dtype == np.float64
    assert body["radius"] >= 0
    with pytest.raises(kinsweep.Error, match="no_such_body"):
        panda.body("no_such_body")


def test_options():
    model = kinsweep.load_model(PANDA_URDF, srdf=PANDA_SRDF, revolute_op="circ1",
                                joint_ops={"panda_joint1": "circn:6"}, safety_distance=0.05)
    assert model.safety_distance == 0.05


def test_yaml_model_file():
    from pathlib import Path

    yaml = Path(__file__).resolve().parents[2] / "models" / "justin_like" / "justin_like.yaml"
    model = kinsweep.load_model(yaml)
    assert ("vehicle", "planar") in model.inputs
    assert "vehicle/location" in model.frames and "vehicle/location" not in model.links


def test_errors_are_value_errors_naming_the_input(tmp_path):
    assert issubclass(kinsweep.Error, ValueError)
    with pytest.raises(kinsweep.Error, match="missing.urdf"):
        kinsweep.load_model(tmp_path / "missing.urdf")
    with pytest.raises(kinsweep.Error, match="panda_joint1"):
        kinsweep.load_model(PANDA_URDF, joint_ops={"panda_joint1": "no_such_op"})
    with pytest.raises(kinsweep.Error, match="no_such_joint"):
        kinsweep.load_model(PANDA_URDF, joint_ops={"no_such_joint": "circ1"})
    with pytest.raises(kinsweep.Error):
        kinsweep.load_model(tmp_path / "robot.txt")
    # The place of the error as attributes (ErrorContext).
    with pytest.raises(kinsweep.Error) as info:
        kinsweep.load_model(PANDA_URDF, joint_ops={"panda_joint1": "no_such_op"})
    assert info.value.joint == "panda_joint1"
    assert info.value.line == 0 and info.value.key == ""
    assert "no_such_op" in info.value.detail and "panda_joint1" not in info.value.detail
    bad = tmp_path / "bad.yaml"
    bad.write_text("root: w\nsafety_distance: far\n")
    with pytest.raises(kinsweep.Error) as info:
        kinsweep.load_model(bad)
    assert (info.value.file, info.value.line, info.value.key) == (str(bad), 2, "safety_distance")


def test_srdf_warnings(tmp_path):
    srdf = tmp_path / "extra.srdf"
    srdf.write_text('<robot name="panda"><disable_collisions link1="panda_link0" link2="no_such_link" '
                    'reason="Never"/></robot>')
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        kinsweep.load_model(PANDA_URDF, srdf=srdf)
    assert any("no_such_link" in str(w.message) for w in caught)
    assert all(issubclass(w.category, UserWarning) for w in caught)


STL = ("solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\n"
       "endfacet\nendsolid t\n")


def test_package_paths(tmp_path):
    (tmp_path / "pkg").mkdir()
    (tmp_path / "pkg" / "t.stl").write_text(STL)
    urdf = tmp_path / "r.urdf"
    urdf.write_text('<?xml version="1.0"?><robot name="r"><link name="base"><collision><geometry>'
                    '<mesh filename="package://mine/t.stl"/></geometry></collision></link></robot>')
    with pytest.raises(kinsweep.Error, match="package://mine/t.stl"):
        kinsweep.load_model(urdf)
    model = kinsweep.load_model(urdf, package_paths={"mine": tmp_path / "pkg"})
    assert model.bodies == ["base"]
    xacro = tmp_path / "robot.urdf.xacro"
    xacro.write_text("<robot/>")
    with pytest.raises(kinsweep.Error, match="xacro"):
        kinsweep.load_model(xacro)
