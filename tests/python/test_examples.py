"""docs/examples/python run as written (with small sizes) against a real graindemd: the
campaign with its Mohr–Coulomb plot, and the dashboard poller."""

import math
import os
import subprocess
import sys

import numpy as np
import pytest

import graindem

SMALL = ["--particles", "150", "--box-mm", "9", "--stresses", "25e3,75e3",
         "--max-shear-ratio", "0.04"]


def run(script, *args, cwd, timeout=120):
    env = dict(os.environ, PYTHONPATH=os.path.dirname(os.path.dirname(graindem.__file__)))
    out = subprocess.run([sys.executable, str(script), *args], capture_output=True, text=True,
                         cwd=cwd, timeout=timeout, env=env)
    assert out.returncode == 0, out.stdout + out.stderr
    return out.stdout


def test_the_campaign_example_fits_and_plots_mohr_coulomb(server, source_dir, tmp_path):
    script = source_dir / "docs/examples/python/campaign_mohr_coulomb.py"
    out = run(script, "--server", server.address, *SMALL, "-o", "fit.png", cwd=tmp_path)
    assert "consolidation, walls closing" in out and "servo to equilibrium" in out
    png = (tmp_path / "fit.png").read_bytes()
    assert png.startswith(b"\x89PNG") and len(png) > 10_000

    c = graindem.read_campaign(tmp_path / "campaign.h5")
    t = c.table
    assert list(t["normal_stress_pa"]) == [25e3, 75e3]
    assert [x.normal_stress_pa for x in c.tests] == [25e3, 75e3]
    for k, test in enumerate(c.tests):
        assert t["peak_shear_stress_pa"][k] == pytest.approx(test.peak["shear_stress_pa"])
        assert t["initial_void_ratio"][k] == pytest.approx(test.attrs["specimen_void_ratio"])
    # The file's Mohr–Coulomb lines are the least-squares lines through the table.
    for name, fit in (("peak", c.peak_fit), ("residual", c.residual_fit)):
        slope, intercept = np.polyfit(t["normal_stress_pa"], t[name + "_shear_stress_pa"], 1)
        assert fit["friction_angle_deg"] == pytest.approx(math.degrees(math.atan(slope)), abs=1e-6)
        assert fit["cohesion_pa"] == pytest.approx(intercept, abs=1e-3)
        assert fit["r_squared"] == pytest.approx(1.0)  # two points
    with graindem.Client(server.address) as client:
        job = next(client.list(kinds=["JOB_KIND_CAMPAIGN"]))
    assert job.result.peak_friction_angle_deg == pytest.approx(c.peak_fit["friction_angle_deg"])


def test_the_dashboard_lists_every_job_once(server, source_dir, tmp_path):
    with graindem.Client(server.address) as client:
        client.wait(client.submit(source_dir / "docs/examples/oblique_impact.json").name)
        jobs = list(client.list())
    out = run(source_dir / "docs/examples/python/dashboard.py", "--server", server.address,
              "--once", cwd=tmp_path)
    lines = out.splitlines()
    assert f"{len(jobs)} jobs," in lines[0]
    assert [l.split()[0] for l in lines[1:]] == [j.name for j in jobs]
    assert all(" SUCCEEDED " in l for l in lines[1:])
