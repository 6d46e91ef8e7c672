"""Monitor.sweep_json() is the document of `kinsweep sweep --json`."""

import json
import os
import subprocess

import numpy as np
import pytest

import kinsweep
from conftest import PANDA_SRDF, PANDA_URDF, panda_state


def check_contract(doc, model):
    assert set(doc) == {"root", "safety_distance", "bodies", "pairs", "stop", "pairs_subdivided", "subdivision_boxes"}
    assert doc["root"] == model.root and doc["safety_distance"] == model.safety_distance
    assert [b["name"] for b in doc["bodies"]] == model.bodies
    assert [(p["a"], p["b"], p["frame"]) for p in doc["pairs"]] == model.pairs
    for body in doc["bodies"]:
        assert body["volumes"][-1]["frame"] == model.root
        for v in body["volumes"]:
            assert np.asarray(v["points"]).shape[1] == 3


def test_sweep_json_matches_volumes_and_cycle(panda, monitor):
    r = monitor.cycle(panda_state())
    doc = monitor.sweep_json()
    check_contract(doc, panda)
    assert doc["stop"] == r.stop
    assert [p["distance"] for p in doc["pairs"]] == list(r.distances)
    body = doc["bodies"][panda.bodies.index("panda_hand")]
    for v, (frame, radius, points) in zip(body["volumes"], monitor.volumes("panda_hand")):
        assert (v["frame"], v["radius"]) == (frame, radius)
        np.testing.assert_array_equal(np.asarray(v["points"]), points)


@pytest.mark.skipif(not os.environ.get("KINSWEEP_CLI"), reason="KINSWEEP_CLI (path of the kinsweep binary) not set")
def test_sweep_json_equals_cli(panda, monitor, tmp_path):
    state = panda_state(0.8)
    state_file = tmp_path / "state.json"
    state_file.write_text(json.dumps(state))
    run = subprocess.run([os.environ["KINSWEEP_CLI"], "sweep", str(PANDA_URDF), "--srdf", str(PANDA_SRDF),
                          "--state", str(state_file), "--json"], capture_output=True, text=True, timeout=60)
    assert run.returncode in (0, 3), run.stderr
    cli = json.loads(run.stdout)
    monitor.cycle(state)
    ours = monitor.sweep_json()
    check_contract(cli, panda)
    # Same keys, names, frames, point counts and volumes; distances equal up to the
    # GJK tolerance (the CLI reports its second, warm-started cycle).
    assert ours["stop"] == cli["stop"]
    for b_ours, b_cli in zip(ours["bodies"], cli["bodies"]):
        assert b_ours.keys() == b_cli.keys() and b_ours["name"] == b_cli["name"] and b_ours["link"] == b_cli["link"]
        for v_ours, v_cli in zip(b_ours["volumes"], b_cli["volumes"], strict=True):
            assert v_ours["frame"] == v_cli["frame"]
            assert v_ours["radius"] == pytest.approx(v_cli["radius"], rel=1e-12, abs=1e-15)
            np.testing.assert_allclose(v_ours["points"], v_cli["points"], rtol=1e-12, atol=1e-15)
    assert len(ours["pairs"]) == len(cli["pairs"])
    for p_ours, p_cli in zip(ours["pairs"], cli["pairs"]):
        assert p_ours.keys() == p_cli.keys()
        assert (p_ours["a"], p_ours["b"], p_ours["frame"]) == (p_cli["a"], p_cli["b"], p_cli["frame"])
        assert p_ours["distance"] == pytest.approx(p_cli["distance"], rel=1e-9, abs=1e-12)


@pytest.mark.skipif(not os.environ.get("KINSWEEP_CLI"), reason="KINSWEEP_CLI (path of the kinsweep binary) not set")
def test_error_message_equals_cli(tmp_path, panda, monitor):
    state = {"joints": {"panda_joint3": {"interval": [0.5, 0.1]}}}
    state_file = tmp_path / "state.json"
    state_file.write_text(json.dumps(state))
    run = subprocess.run([os.environ["KINSWEEP_CLI"], "check", str(PANDA_URDF), "--state", str(state_file)],
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 2
    with pytest.raises(kinsweep.Error) as e:
        monitor.set_state(state)
    # Same message; only the source differs ("state file '<path>'" vs "state").
    # (Warnings about the model, e.g. overlapping rigid pairs, may come first.)
    error_line = next(line for line in run.stderr.splitlines() if line.startswith("kinsweep: error: "))
    cli_message = error_line.removeprefix("kinsweep: error: ")
    assert cli_message.replace(f"state file '{state_file}'", "state") == str(e.value)
