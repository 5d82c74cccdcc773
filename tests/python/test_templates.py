"""The Templates service through graindem.Client: list, get, create (a job), delete, and the
created template's library file read with read_template_library."""

import math

import grpc
import pytest

import graindem
from graindem import jobs_pb2, templates_pb2

Y00 = 0.5 / math.sqrt(math.pi)  # real spherical harmonic of degree 0


def test_builtin_templates_are_listed_and_got(client):
    templates = list(client.templates.list())
    names = [t.name for t in templates]
    assert "templates/sphere" in names
    assert names == sorted(names)
    assert list(client.templates.list(page_size=2)) == templates
    sphere = client.templates.get("sphere")
    assert sphere.library == "builtin" and sphere.kind == templates_pb2.TEMPLATE_KIND_SPHERE
    assert len(sphere.spheres) == 1  # full view by default
    assert len(client.templates.get("sphere", full=False).spheres) == 0
    with pytest.raises(graindem.NotFoundError):
        client.templates.get("no-such-template")
    with pytest.raises(graindem.FailedPreconditionError):
        client.templates.delete("sphere")
    clumps = client.templates.builtin_clumps()
    assert len(clumps) == 10 and "templates/sphere" not in clumps
    assert all(client.templates.get(n, full=False).library == "builtin:nist-sand.h5" for n in clumps)


def test_a_template_is_created_read_and_deleted(client, tmp_path):
    radius = 0.6e-3
    spec = {"template_id": "ball", "spherical_harmonics": {"degree": 0,
                                                           "coefficients_m": [radius / Y00]},
            "clump": {"max_spheres": 4}}
    job = client.templates.create(spec, display_name="a 1.2 mm ball")
    assert job.kind == jobs_pb2.JOB_KIND_TEMPLATE
    done = client.wait(job.name)
    assert list(done.result.template_names) == ["templates/ball"]

    t = client.templates.get("templates/ball")
    assert t.library == "created"
    # The particle's properties come from the surface: a sphere of radius 0.6 mm.
    assert t.volume_m3 == pytest.approx(4 / 3 * math.pi * radius ** 3, rel=1e-6)
    assert t.equivalent_diameter_m == pytest.approx(2 * radius, rel=1e-6)
    assert t.sphericity == pytest.approx(1.0, abs=1e-3)
    assert 1 <= len(t.spheres) <= 4

    with pytest.raises(graindem.AlreadyExistsError) as e:
        client.templates.create(spec)
    assert e.value.code == grpc.StatusCode.ALREADY_EXISTS

    lib_path = tmp_path / "ball.h5"
    client.fetch(done.name, lib_path)
    lib = graindem.read_template_library(lib_path)
    assert [x.name for x in lib.templates] == ["ball"]
    ball = lib.templates[0]
    assert ball.descriptors["volume"] == pytest.approx(t.volume_m3, rel=1e-12)
    assert ball.spheres.shape == (len(t.spheres), 4)
    assert ball.sh_degree == 0 and ball.sh_coefficients[0] == pytest.approx(radius / Y00)
    assert lib.frame().loc["ball", "sphericity"] == pytest.approx(t.sphericity, rel=1e-12)

    client.templates.delete("ball")
    with pytest.raises(graindem.NotFoundError):
        client.templates.get("ball")


def test_a_bad_template_spec_names_the_field(client):
    spec = {"template_id": "bad", "spherical_harmonics": {"degree": 0, "coefficients_m": [1e-3]},
            "clump": {"p_max": 1.5}}
    with pytest.raises(graindem.InvalidArgumentError) as e:
        client.templates.create(spec)
    assert e.value.field == "spec.template_build.clump.p_max"
