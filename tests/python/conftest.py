"""Fixtures of the Python client tests: a real graindemd from the build folder, on a free
loopback port (--listen 127.0.0.1:0, read back from --port-file) with a temporary --data-dir.
CTest sets GRAINDEM_BINARY_DIR, GRAINDEM_SOURCE_DIR and PYTHONPATH (the package built into
<build>/python by the graindem_python target)."""

import os
import pathlib
import signal
import subprocess
import time

import grpc
import pytest

import graindem

BINARY_DIR = pathlib.Path(os.environ.get("GRAINDEM_BINARY_DIR", "build")).resolve()
SOURCE_DIR = pathlib.Path(os.environ.get("GRAINDEM_SOURCE_DIR",
                                         pathlib.Path(__file__).parents[2])).resolve()


class Server:
    """A graindemd process; ``stop()`` sends SIGTERM and waits (it drains and exits 0)."""

    def __init__(self, data_dir, extra_args=()):
        self.data_dir = pathlib.Path(data_dir)
        self.data_dir.mkdir(parents=True, exist_ok=True)
        port_file = self.data_dir / "port"
        exe = BINARY_DIR / "graindemd"
        if not exe.exists():
            pytest.fail(f"{exe} not built (cmake --build build --target graindemd)")
        self.log_path = self.data_dir / "graindemd.log"
        with open(self.log_path, "ab") as log:
            self.proc = subprocess.Popen(
                [str(exe), "--listen", "127.0.0.1:0", "--data-dir", str(self.data_dir),
                 "--port-file", str(port_file), "--engine-threads", "1", *extra_args],
                stdout=log, stderr=subprocess.STDOUT)
        deadline = time.monotonic() + 10.0
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                pytest.fail(f"graindemd exited with {self.proc.returncode}: {self.log()}")
            if port_file.exists() and port_file.read_text().strip():
                break
            time.sleep(0.02)
        else:
            self.stop()
            pytest.fail("graindemd did not write its port file within 10 s: " + self.log())
        self.address = "127.0.0.1:" + port_file.read_text().strip()
        channel = grpc.insecure_channel(self.address)
        grpc.channel_ready_future(channel).result(timeout=10)
        channel.close()

    def log(self):
        return self.log_path.read_text(errors="replace")

    def stop(self):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        return self.proc.returncode


@pytest.fixture(scope="session")
def server(tmp_path_factory):
    s = Server(tmp_path_factory.mktemp("graindemd-data"))
    yield s
    assert s.stop() == 0, s.log()


@pytest.fixture()
def client(server):
    with graindem.Client(server.address) as c:
        yield c


@pytest.fixture(scope="session")
def source_dir():
    return SOURCE_DIR


@pytest.fixture(scope="session")
def binary_dir():
    return BINARY_DIR
