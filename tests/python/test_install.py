"""`pip install clients/python` works offline: the stubs are generated from proto/ while the
package builds (a copy of clients/python, so the checkout is left as it was)."""

import os
import shutil
import subprocess
import sys

import graindem


def test_pip_installs_the_package_with_stubs_generated_from_the_protos(source_dir, tmp_path):
    src = tmp_path / "python"
    shutil.copytree(source_dir / "clients/python", src,
                    ignore=shutil.ignore_patterns("build", "*.egg-info", "__pycache__", "v1"))
    site = tmp_path / "site"
    env = dict(os.environ, GRAINDEM_PROTO_DIR=str(source_dir / "proto"), PIP_NO_INPUT="1",
               PIP_DISABLE_PIP_VERSION_CHECK="1")
    out = subprocess.run([sys.executable, "-m", "pip", "install", "--no-index", "--quiet",
                          "--target", str(site), str(src)],
                         capture_output=True, text=True, env=env, timeout=240)
    assert out.returncode == 0, out.stdout + out.stderr
    assert (site / "graindem/v1/jobs_pb2_grpc.py").exists()
    check = ("import graindem, graindem.v1.jobs_pb2 as j; "
             "print(graindem.__file__, graindem.__version__, graindem.API_VERSION, "
             "'job_total_steps' in j.Progress.DESCRIPTOR.fields_by_name)")
    run = subprocess.run([sys.executable, "-c", check], capture_output=True, text=True,
                         cwd=tmp_path, env=dict(os.environ, PYTHONPATH=str(site)), timeout=60)
    assert run.returncode == 0, run.stderr
    path, version, api, fields = run.stdout.split()
    assert path.startswith(str(site))
    assert (version, api, fields) == (graindem.__version__, "graindem.v1", "True")
    assert version.split(".")[0] == api.rsplit("v", 1)[1]  # the major version is the API's
