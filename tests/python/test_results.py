"""The result readers on files graindemd made: a specimen, and the refusal of a file of
another kind."""

import numpy as np
import pytest

import graindem


@pytest.fixture(scope="module")
def specimen_file(server, tmp_path_factory):
    spec = {"specimen": {"particle_count": 150, "seed": 5, "accuracy": "ACCURACY_FAST",
                         "box_size_m": {"x": 0.009, "y": 0.009, "z": 0.027}}}
    path = tmp_path_factory.mktemp("specimen") / "specimen.h5"
    with graindem.Client(server.address) as c:
        job = c.wait(c.submit(spec).name)
        c.fetch(job.name, path)
    return path, job


def test_a_specimen_reads_with_its_bodies_walls_and_state(specimen_file):
    path, job = specimen_file
    s = graindem.read_specimen(path)
    assert isinstance(graindem.read_result(path), graindem.Specimen)
    n = len(s.bodies["mass_kg"])
    assert n == job.result.bodies == 150
    assert s.bodies["position_m"].shape == (n, 3)
    assert s.shape_names == ["sphere"]
    assert s.wall_names[:2] == ["bottom", "top"]
    # Void ratio e = A h / V_s − 1 from the bodies' volumes and the wall gap.
    area = s.attrs["box_x_m"] * s.attrs["box_y_m"]
    solid = s.bodies["volume_m3"].sum()
    assert s.state["solid_volume_m3"] == pytest.approx(solid, rel=1e-12)
    assert s.state["void_ratio"] == pytest.approx(area * s.state["height_m"] / solid - 1, rel=1e-9)
    assert s.state["void_ratio"] == pytest.approx(job.result.void_ratio)
    assert s.state["equilibrium"] == 1
    assert s.state["unbalanced_force_ratio"] <= 0.01
    assert s.state["contact_stress_pa"].shape == (3, 3)
    # Every sphere lies between the bottom and top walls, which are height_m apart.
    z = s.bodies["position_m"][:, 2]
    bottom, top = s.walls["point_m"][0][2], s.walls["point_m"][1][2]
    assert top - bottom == pytest.approx(s.state["height_m"])
    assert np.all(z > bottom) and np.all(z < top)
    assert s.material["friction"] == pytest.approx(0.4)


def test_a_reader_refuses_another_kind_of_file(specimen_file):
    path, _ = specimen_file
    with pytest.raises(ValueError, match="graindem.specimen"):
        graindem.read_shear_result(path)
