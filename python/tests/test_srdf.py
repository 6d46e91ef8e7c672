"""generate_collision_matrix and write_srdf: a bare Panda URDF gets an SRDF that loads."""

import pytest

import kinsweep
from conftest import DATA

# Until kinsweep/__init__.py re-exports them, the functions live in the compiled module.
from kinsweep import generate_collision_matrix, write_srdf

PRIMITIVES = DATA / "panda" / "panda_primitives.urdf"


def test_matrix_is_seeded_and_its_srdf_disables_the_pairs(tmp_path):
    with pytest.warns(UserWarning):  # the hand inside link 7: a rigid pair, named by the loader
        bare = kinsweep.load_model(PRIMITIVES)
    calls = []
    matrix = generate_collision_matrix(bare, samples=200, seed=3, progress=lambda d, n: calls.append((d, n)))
    assert calls[-1] == (200, 200)
    assert matrix == generate_collision_matrix(bare, samples=200, seed=3)
    assert set(matrix["counts"]) == {"Adjacent", "Default", "Always", "Never"}
    assert sum(matrix["counts"].values()) == len(matrix["disabled"])
    assert matrix["enabled"] + len(matrix["disabled"]) == matrix["link_pairs"]
    assert ("panda_link0", "panda_link1", "Adjacent") in matrix["disabled"]

    srdf = tmp_path / "panda.srdf"
    write_srdf(srdf, bare.name, matrix["disabled"])
    filtered = kinsweep.load_model(PRIMITIVES, srdf=srdf)  # the hand and link 7 now disabled: no warning
    assert len(filtered.pairs) < len(bare.pairs)


def test_errors_name_the_input(tmp_path):
    with pytest.warns(UserWarning):
        bare = kinsweep.load_model(PRIMITIVES)
    with pytest.raises(kinsweep.Error, match="samples"):
        generate_collision_matrix(bare, samples=0)
    with pytest.raises(kinsweep.Error, match="nonexistent_kinsweep_dir"):
        write_srdf(tmp_path / "nonexistent_kinsweep_dir" / "x.srdf", "panda", [("a", "b", "Never")])
