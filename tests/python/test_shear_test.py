"""One direct shear test of 400 spheres (docs/examples/shear_test_job.json, fast preset, sheared
to 10 %) watched with graindem.Client and `graindem watch` at the same time: progress that says
where the job is (the stress against the target, the equilibrium criteria, the steps planned
and the time left), force-chain snapshots, and the result read with read_shear_result."""

import json
import math
import os
import re
import subprocess
import sys

import numpy as np
import pytest

import graindem
from graindem import jobs_pb2

SIGMA_N = 50e3
MAX_RATIO = 0.1

# One pattern for the lines of both clients (client/lab_submit.cc LabJobLine,
# graindem.progress.progress_text).
NUM = r"-?\d+\.\d+"
LINE = re.compile(
    r"^jobs/shear RUNNING +\d+\.\d %  (?P<figures>"
    rf"consolidation, walls closing: sigma_v {NUM} of 50\.000 kPa  height {NUM} mm "
    rf"\(stops near {NUM} mm\)  e {NUM}"
    rf"|consolidation, servo to equilibrium: sigma_v {NUM} of 50\.000 kPa  first equilibrium "
    rf"check pending  e {NUM}"
    rf"|consolidation, servo to equilibrium: sigma_v {NUM} of 50\.000 kPa \(within 1 %\)  "
    r"UFR \S+ \(<= 1e-02\)  Ek/Ec \S+ \(<= 1e-04\)  checks passed [0-3]/3 in a row  "
    rf"e {NUM}"
    rf"|shear {NUM} %  tau {NUM} kPa  sigma_n {NUM} of 50\.000 kPa  e {NUM}"
    r"|starting|insertion)"
    r"(  accuracy fast)?(  step \d+ of ~\d+( \(\d+ steps/s\))?)?"
    r"  ETA (unknown|< 1 s|\d+ s|\d+ min \d\d s)$")


@pytest.fixture(scope="module")
def shear(server, source_dir, binary_dir, tmp_path_factory):
    spec = json.loads((source_dir / "docs/examples/shear_test_job.json").read_text())
    spec["shear_test"]["shear"]["max_shear_ratio"] = MAX_RATIO
    spec["shear_test"]["shear"]["snapshot_ratios"] = [0.0, 0.05, 0.1]
    with graindem.Client(server.address) as c:
        job = c.submit(spec, job_id="shear")
        cli = subprocess.Popen([str(binary_dir / "graindem"), "watch", job.name, "--server",
                                server.address], stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, text=True)
        updates = list(c.watch(job.name, force_chain_interval_s=0.02))
        cli_out, _ = cli.communicate(timeout=60)
        done = c.get(job.name)
        path = tmp_path_factory.mktemp("shear") / "shear_test.h5"
        c.fetch(job.name, path)
    return {"updates": updates, "cli": cli_out, "cli_rc": cli.returncode, "job": done,
            "path": path}


def test_progress_shows_the_stress_against_the_target_and_the_time_left(shear):
    ups = [u for u in shear["updates"] if u.job.state == jobs_pb2.RUNNING]
    assert shear["job"].state == jobs_pb2.SUCCEEDED, shear["job"].error.message
    approach = [u.progress for u in ups if u.progress.phase == "approach"]
    servo = [u.progress for u in ups if u.progress.phase == "servo"]
    sheared = [u.progress for u in ups if u.progress.stage == "shear"]
    assert approach and servo and sheared
    for p in approach + servo + sheared:
        assert p.target_stress_pa == SIGMA_N
        assert 0 < p.job_step <= p.job_total_steps
    # The walls close towards the expected height; the vertical stress builds up to the target.
    heights = [p.height_m for p in approach]
    assert heights == sorted(heights, reverse=True)
    assert all(p.expected_height_m > 0 and p.normal_stress_pa < SIGMA_N for p in approach)
    # The servo phase reports the equilibrium criterion's three figures and their limits.
    for p in servo:
        q = p.equilibrium
        assert (q.checks_required, q.stress_tolerance) == (3, 0.01)
        assert (q.max_unbalanced_force_ratio, q.max_kinetic_energy_ratio) == (0.01, 1e-4)
        assert 0 <= q.checks_passed <= min(q.checks, 3)
    assert any(p.equilibrium.checks > 0 for p in servo)
    # The job's steps are planned from the start: the first estimate made while the walls still
    # close is within 25 % of the steps the job took, the last within 1000 steps (the shear
    # stage's own count is exact).
    steps = shear["job"].result.steps
    assert approach[0].job_total_steps == pytest.approx(steps, rel=0.25)
    assert sheared[-1].job_total_steps == pytest.approx(steps, abs=1000)
    assert sheared[-1].fraction > 0.9
    # Once a rate is measured the time left is known, and it falls as the job runs.
    eta = [p.eta_s for p in approach + servo + sheared if p.time_steps_per_second > 0]
    assert eta and all(e > 0 for e in eta)
    assert eta[-1] < eta[0]
    # In the last stage the time left is the steps left over the rate measured in it.
    for p in sheared:
        if p.time_steps_per_second > 0:
            left = p.job_total_steps - p.job_step
            assert p.eta_s == pytest.approx(left / p.time_steps_per_second, rel=1e-9)


def test_both_clients_print_the_same_progress_lines(shear):
    py = [u.text for u in shear["updates"] if u.job.state == jobs_pb2.RUNNING]
    cli = [l for l in shear["cli"].splitlines() if l.startswith("jobs/shear RUNNING")]
    assert shear["cli_rc"] == 0, shear["cli"]
    assert py and cli
    for line in py + cli:
        assert LINE.match(line), line
    def seen(lines):
        # The stage before the first figures may be too short to be seen by both.
        return {LINE.match(l).group("figures").split(" ")[0] for l in lines} - {"starting",
                                                                              "insertion"}
    assert seen(py) == seen(cli) == {"consolidation,", "shear"}


def test_force_chain_snapshots_are_strong_contacts_strongest_first(shear):
    snaps = [u.force_chains for u in shear["updates"] if u.force_chains is not None]
    times = [s.simulated_time_s for s in snaps]
    assert times == sorted(times)
    snaps = [s for s in snaps if s.contact_count > 0]  # none while the walls first close
    assert len(snaps) >= 3
    for s in snaps:
        a = graindem.force_chain_arrays(s)
        f = a["normal_force_n"]
        assert len(f) == len(a["body_i"]) == len(a["point_m"]) > 0
        assert np.all(f > a["mean_normal_force_n"])
        assert np.all(np.diff(f) <= 0)
        assert a["contact_count"] >= len(f)
        assert np.all((a["body_j"] >= -1) & (a["body_i"] >= 0) & (a["body_i"] < 400))


def test_the_shear_result_reads_into_a_frame_with_peak_residual_and_snapshots(shear):
    r = graindem.read_shear_result(shear["path"])
    job = shear["job"]
    s = r.series
    assert {"shear_ratio", "shear_stress_pa", "normal_stress_pa", "void_ratio",
            "dilation"} <= set(s.columns)
    assert r.units["shear_stress_pa"].startswith("Pa")
    assert s["shear_ratio"].iloc[-1] == pytest.approx(MAX_RATIO, abs=0.003)
    assert np.all(np.diff(s["shear_ratio"]) > 0)
    # Peak and residual follow from the series as docs/direct-shear.md defines them.
    assert r.peak["shear_stress_raw_pa"] == pytest.approx(s["shear_stress_pa"].max())
    assert r.peak["shear_stress_pa"] <= r.peak["shear_stress_raw_pa"]
    tail = s[s["shear_ratio"] >= r.residual["from_ratio"] - 1e-12]
    assert r.residual["shear_stress_pa"] == pytest.approx(tail["shear_stress_pa"].mean(), rel=1e-9)
    phi = math.degrees(math.atan(r.peak["shear_stress_pa"] / r.normal_stress_pa))
    assert r.peak["friction_angle_deg"] == pytest.approx(phi, abs=1e-9)
    assert job.result.peak_friction_angle_deg == pytest.approx(r.peak["friction_angle_deg"])
    assert r.normal_stress_pa == SIGMA_N
    assert r.attrs["accuracy"] == "fast" and r.attrs["bodies"] == 400
    # Snapshots in shear-ratio order, the peak last, each with its contact list.
    assert list(r.snapshots)[-1] == "peak"
    ratios = [x.shear_ratio for x in r.snapshots.values() if x.label != "peak"]
    assert ratios == sorted(ratios) and len(ratios) == 3
    fc = r.snapshots["peak"].force_chains
    assert fc["point_m"].shape == (len(fc["normal_force_n"]), 3)
    assert r.snapshots["peak"].arrays["fabric_tensor"].shape == (3, 3)
    assert np.trace(r.snapshots["peak"].arrays["fabric_tensor"]) == pytest.approx(1.0)


def test_the_force_chain_network_example_runs_on_the_result(shear, source_dir):
    script = source_dir / "docs/examples/python/force_chain_network.py"
    env = dict(os.environ, PYTHONPATH=os.path.dirname(os.path.dirname(graindem.__file__)))
    out = subprocess.run([sys.executable, str(script), str(shear["path"]), "--snapshot", "peak"],
                         capture_output=True, text=True, timeout=60, env=env)
    assert out.returncode == 0, out.stderr
    assert "bodies" in out.stdout and "strong" in out.stdout
