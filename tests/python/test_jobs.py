"""The Jobs service through graindem.Client against a real graindemd: submit, get, list, watch,
cancel, fetch (resumed and verified), and errors as exceptions carrying the status and field."""

import hashlib
import json

import grpc
import pytest

import graindem
from graindem import jobs_pb2


def impact_scene(source_dir, duration_s=None):
    scene = json.loads((source_dir / "docs/examples/oblique_impact.json").read_text())
    if duration_s is not None:
        scene["duration_s"] = duration_s
    return scene


def test_scene_job_runs_and_its_result_is_fetched_resumed_and_verified(client, source_dir,
                                                                       tmp_path):
    job = client.submit(source_dir / "docs/examples/oblique_impact.json", job_id="impact")
    assert job.name == "jobs/impact"
    assert job.state == jobs_pb2.QUEUED
    updates = list(client.watch("impact"))
    assert updates, "WatchJob sent nothing"
    assert updates[-1].job.state == jobs_pb2.SUCCEEDED
    steps = [u.progress.step for u in updates]
    assert steps == sorted(steps)
    assert all(u.text.startswith("jobs/impact ") for u in updates)
    done = client.get("jobs/impact")
    assert done.result.sha256_hex and done.result.size_bytes > 0
    # The scene as sent, verbatim (scene_json), and the run's figures match the result file.
    assert done.spec.scene_json == (source_dir / "docs/examples/oblique_impact.json").read_text()

    # An interrupted download: the first 1000 bytes, then resumed to the end.
    out = tmp_path / "impact.h5"
    assert client.fetch_part("impact", out, 1000) == 1000
    digest = client.fetch("impact", out)
    assert digest == done.result.sha256_hex
    data = out.read_bytes()
    assert len(data) == done.result.size_bytes
    assert hashlib.sha256(data).hexdigest() == done.result.sha256_hex
    assert not (tmp_path / "impact.h5.part").exists()

    run = graindem.read_run_file(out)
    assert run.attrs["steps"] == done.result.steps
    assert run.attrs["simulated_time_s"] == pytest.approx(done.result.simulated_time_s)
    assert len(run.bodies["mass_kg"]) == done.result.bodies == 2
    assert run.timeseries["time_s"].iloc[-1] == pytest.approx(done.result.simulated_time_s)
    assert run.trajectory["position_m"].shape[1:] == (2, 3)
    assert isinstance(graindem.read_result(out), graindem.RunFile)


def test_a_corrupted_partial_download_is_refused_and_removed(client, source_dir, tmp_path):
    client.wait(client.submit(impact_scene(source_dir, 1e-3)).name)
    job = next(client.list(states=["SUCCEEDED"]))
    out = tmp_path / "bad.h5"
    client.fetch_part(job.name, out, 64)
    part = tmp_path / "bad.h5.part"
    raw = bytearray(part.read_bytes())
    raw[10] ^= 0xFF
    part.write_bytes(bytes(raw))
    with pytest.raises(graindem.DigestMismatchError):
        client.fetch(job.name, out)
    assert not part.exists() and not out.exists()
    assert client.fetch(job.name, out) == job.result.sha256_hex


def test_refused_requests_raise_with_the_status_code_and_the_field(client):
    spec = {"shear_test": {"specimen": {"particle_count": 50},
                           "shear": {"max_shear_ratio": 1.5}}}
    with pytest.raises(graindem.InvalidArgumentError) as e:
        client.submit(spec)
    assert e.value.code == grpc.StatusCode.INVALID_ARGUMENT
    assert e.value.field == "spec.shear_test.shear.max_shear_ratio"
    assert "(0, 1)" in e.value.message
    assert isinstance(e.value, graindem.GraindemError)

    with pytest.raises(graindem.NotFoundError) as e:
        client.get("no-such-job")
    assert e.value.code == grpc.StatusCode.NOT_FOUND

    with pytest.raises(graindem.InvalidArgumentError) as e:
        client.get("jobs/Not_A_Name")
    assert e.value.field == "name"

    # A field the API does not have is refused before anything is sent, naming it.
    with pytest.raises(graindem.InvalidArgumentError) as e:
        client.submit({"materials": [], "no_such_field": 1})
    assert "no_such_field" in e.value.message


def test_a_running_job_is_cancelled_and_wait_raises(client, source_dir, tmp_path):
    job = client.submit(impact_scene(source_dir, 5.0), job_id="long-impact")  # 5e7 steps
    for u in client.watch(job.name):
        if u.job.state == jobs_pb2.RUNNING and u.progress.step > 0:
            break
    cancelled = client.cancel(job.name)
    assert cancelled.state in (jobs_pb2.RUNNING, jobs_pb2.CANCELLED)
    with pytest.raises(graindem.JobFailedError) as e:
        client.wait(job.name)
    assert e.value.job.state == jobs_pb2.CANCELLED
    with pytest.raises(graindem.FailedPreconditionError):
        client.fetch(job.name, tmp_path / "none.h5")
    with pytest.raises(graindem.FailedPreconditionError):
        client.cancel(job.name)


def test_list_pages_through_every_job_newest_first_and_submit_is_idempotent(client, source_dir):
    scene = impact_scene(source_dir, 1e-3)
    a = client.submit(scene, request_id="same-request")
    b = client.submit(scene, request_id="same-request")
    assert a.name == b.name
    with pytest.raises(graindem.InvalidArgumentError) as e:
        client.submit(impact_scene(source_dir, 2e-3), request_id="same-request")
    assert e.value.field == "request_id"
    client.wait(a.name)
    everything = list(client.list())
    paged = list(client.list(page_size=1))
    assert [j.name for j in paged] == [j.name for j in everything]
    assert len(everything) >= 2
    times = [j.create_time_unix_ms for j in everything]
    assert times == sorted(times, reverse=True)
    scenes = list(client.list(kinds=[jobs_pb2.JOB_KIND_SCENE], states=["SUCCEEDED"]))
    assert a.name in [j.name for j in scenes]
    assert all(j.state == jobs_pb2.SUCCEEDED for j in scenes)


def test_a_token_server_refuses_calls_without_the_token(tmp_path):
    from conftest import Server
    token = tmp_path / "token"
    token.write_text("s3cret-token\n")
    s = Server(tmp_path / "data", ["--token-file", str(token)])
    try:
        with graindem.Client(s.address) as c:
            with pytest.raises(graindem.UnauthenticatedError):
                list(c.list())
        with graindem.Client(s.address, token="s3cret-token") as c:
            assert list(c.list()) == []
    finally:
        assert s.stop() == 0
