"""A client of graindemd's graindem.v1 API (docs/api.md): jobs and templates.

Every method returns the protobuf messages of the API (``graindem.v1.jobs_pb2.Job``, …) and
raises a ``graindem.GraindemError`` subclass when the server refuses a call."""

import collections
import hashlib
import json
import os
import secrets
import time

import grpc
from google.protobuf import json_format

from graindem.errors import (DigestMismatchError, InvalidArgumentError, JobFailedError,
                             error_from_rpc)
from graindem.progress import progress_text
from graindem.v1 import jobs_pb2, jobs_pb2_grpc, scene_pb2, templates_pb2, templates_pb2_grpc

TERMINAL_STATES = (jobs_pb2.SUCCEEDED, jobs_pb2.FAILED, jobs_pb2.CANCELLED)

# JobSpec fields (JSON mapping names and proto names) that mark a JSON document as a job spec
# rather than a scene.
_JOB_SPEC_KEYS = {"displayName", "display_name", "scene", "sceneJson", "scene_json", "specimen",
                  "shearTest", "shear_test", "campaign", "templateBuild", "template_build"}


def job_name(name_or_id):
    """ "abc" → "jobs/abc"; a Job message or "jobs/abc" as it is."""
    if isinstance(name_or_id, jobs_pb2.Job):
        return name_or_id.name
    return name_or_id if name_or_id.startswith("jobs/") else "jobs/" + name_or_id


def template_name(name_or_id):
    """ "coarse" → "templates/coarse"."""
    if isinstance(name_or_id, templates_pb2.ShapeTemplate):
        return name_or_id.name
    return name_or_id if name_or_id.startswith("templates/") else "templates/" + name_or_id


def job_spec(spec):
    """A graindem.v1.JobSpec from a JobSpec or Scene message, a dict (the JSON mapping of either),
    JSON text, or the path of a JSON file. Scene JSON text is sent as ``scene_json``, kept
    verbatim in the result file as ``graindem submit scene.json`` does."""
    if isinstance(spec, jobs_pb2.JobSpec):
        return spec
    if isinstance(spec, scene_pb2.Scene):
        out = jobs_pb2.JobSpec()
        out.scene.CopyFrom(spec)
        return out
    text = None
    if isinstance(spec, (str, os.PathLike)):
        s = os.fspath(spec)
        if s.lstrip().startswith("{"):
            text = s
        else:
            with open(s, encoding="utf-8") as f:  # FileNotFoundError names the path
                text = f.read()
        try:
            spec = json.loads(text)
        except json.JSONDecodeError as e:
            raise InvalidArgumentError(grpc.StatusCode.INVALID_ARGUMENT,
                                       f"spec: not JSON ({e})") from None
    if not isinstance(spec, dict):
        raise TypeError("spec: give a JobSpec or Scene message, a dict, JSON text or a JSON file "
                        f"path (got {type(spec).__name__})")
    out = jobs_pb2.JobSpec()
    try:
        if _JOB_SPEC_KEYS.intersection(spec):
            json_format.ParseDict(spec, out)
            return out
        json_format.ParseDict(spec, scene_pb2.Scene())  # unknown fields fail here already
    except json_format.ParseError as e:
        raise InvalidArgumentError(grpc.StatusCode.INVALID_ARGUMENT, f"spec: {e}") from None
    out.scene_json = text if text is not None else json.dumps(spec)
    return out


# One update of a watched job: the Job (state and progress; no spec) and, when a new
# force-chain snapshot is available, the graindem.v1.ForceChainSnapshot (else None). ``text``
# is the line ``graindem watch`` prints for it.
JobUpdate = collections.namedtuple("JobUpdate", "job progress force_chains text")


def force_chain_arrays(snapshot):
    """A ForceChainSnapshot as NumPy arrays: body_i, body_j (−1 = a wall) [n], point_m [n, 3],
    normal_force_n [n] (strongest first), and the snapshot's step, simulated_time_s,
    mean_normal_force_n and contact_count."""
    import numpy as np
    s = snapshot.strong
    return {
        "step": snapshot.step,
        "simulated_time_s": snapshot.simulated_time_s,
        "mean_normal_force_n": snapshot.mean_normal_force_n,
        "contact_count": snapshot.contact_count,
        "body_i": np.array([c.body_i for c in s], dtype=np.int64),
        "body_j": np.array([c.body_j for c in s], dtype=np.int64),
        "point_m": np.array([[c.point_m.x, c.point_m.y, c.point_m.z] for c in s],
                            dtype=float).reshape(-1, 3),
        "normal_force_n": np.array([c.normal_force_n for c in s], dtype=float),
    }


class _Rpc:
    def __init__(self, client):
        self._c = client

    def _call(self, method, request, timeout=True):
        try:
            return method(request, metadata=self._c._metadata,
                          timeout=self._c.timeout_s if timeout else None)
        except grpc.RpcError as e:
            raise error_from_rpc(e) from None


class Templates(_Rpc):
    """The Templates service: ``client.templates.list()``, ``get``, ``create``, ``delete``."""

    def __init__(self, client):
        super().__init__(client)
        self._stub = templates_pb2_grpc.TemplatesStub(client._channel)

    def list(self, full=False, page_size=0):
        """Every template (all pages), in name order; ``full`` includes the member spheres."""
        view = templates_pb2.TEMPLATE_VIEW_FULL if full else templates_pb2.TEMPLATE_VIEW_BASIC
        token = ""
        while True:
            r = self._call(self._stub.ListTemplates, templates_pb2.ListTemplatesRequest(
                page_size=page_size, page_token=token, view=view))
            yield from r.templates
            token = r.next_page_token
            if not token:
                return

    def builtin_clumps(self):
        """The names of every clump template of the server's built-in library (the bundled NIST
        sand), for a specimen's ``template_names`` (``graindem submit --template builtin``)."""
        return [t.name for t in self.list()
                if t.kind == templates_pb2.TEMPLATE_KIND_CLUMP and t.library.startswith("builtin:")]

    def get(self, name, full=True):
        view = templates_pb2.TEMPLATE_VIEW_FULL if full else templates_pb2.TEMPLATE_VIEW_BASIC
        return self._call(self._stub.GetTemplate,
                          templates_pb2.GetTemplateRequest(name=template_name(name), view=view))

    def create(self, spec, job_id=None, request_id=None, display_name=""):
        """Starts the job that builds the template(s); returns it (QUEUED). ``spec`` is a
        TemplateBuildSpec or its JSON mapping as a dict; watch or ``wait`` on the job."""
        if isinstance(spec, dict):
            spec = json_format.ParseDict(spec, jobs_pb2.TemplateBuildSpec())
        req = templates_pb2.CreateTemplateRequest(
            spec=spec, request_id=request_id or secrets.token_hex(8),
            job_id=job_name(job_id) if job_id else "", display_name=display_name)
        return self._call(self._stub.CreateTemplate, req)

    def delete(self, name):
        self._call(self._stub.DeleteTemplate,
                   templates_pb2.DeleteTemplateRequest(name=template_name(name)))


class Client(_Rpc):
    """A connection to graindemd.

    ``address`` is host:port (default $GRAINDEM_SERVER or 127.0.0.1:50051); ``token`` the
    bearer token of a server started with --token-file (default $GRAINDEM_TOKEN); ``tls`` True
    (system roots), the path of a PEM file of root certificates, or PEM bytes; ``timeout_s``
    the deadline of each unary call [s]."""

    def __init__(self, address=None, token=None, tls=False, timeout_s=30.0):
        self.address = address or os.environ.get("GRAINDEM_SERVER", "127.0.0.1:50051")
        token = token if token is not None else os.environ.get("GRAINDEM_TOKEN")
        self.timeout_s = timeout_s
        self._metadata = (("authorization", "Bearer " + token),) if token else ()
        options = [("grpc.max_receive_message_length", 64 << 20)]
        if tls:
            roots = None
            if isinstance(tls, (str, os.PathLike)):
                with open(tls, "rb") as f:
                    roots = f.read()
            elif isinstance(tls, bytes):
                roots = tls
            self._channel = grpc.secure_channel(self.address, grpc.ssl_channel_credentials(roots),
                                                options)
        else:
            self._channel = grpc.insecure_channel(self.address, options)
        self._jobs = jobs_pb2_grpc.JobsStub(self._channel)
        self.templates = Templates(self)
        super().__init__(self)

    def close(self):
        self._channel.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # Jobs.

    def submit(self, spec, job_id=None, request_id=None, display_name=None):
        """Submits a job and returns it (QUEUED). ``spec``: see ``job_spec`` (a JobSpec or Scene,
        a dict, JSON text or a file). A ``request_id`` makes retries idempotent (one is drawn
        when none is given and the call is retried on UNAVAILABLE with it)."""
        s = job_spec(spec)
        if display_name is not None:
            s.display_name = display_name
        req = jobs_pb2.SubmitJobRequest(spec=s, request_id=request_id or secrets.token_hex(8),
                                        job_id=job_name(job_id) if job_id else "")
        for attempt in range(4):
            try:
                return self._jobs.SubmitJob(req, metadata=self._metadata, timeout=self.timeout_s)
            except grpc.RpcError as e:
                if e.code() != grpc.StatusCode.UNAVAILABLE or attempt == 3:
                    raise error_from_rpc(e) from None
                time.sleep(0.2 * 2 ** attempt)

    def get(self, name):
        return self._call(self._jobs.GetJob, jobs_pb2.GetJobRequest(name=job_name(name)))

    def list(self, states=(), kinds=(), include_spec=False, page_size=0):
        """Every job matching the filters (all pages), newest first. ``states`` and ``kinds``
        are JobState / JobKind values or names ("RUNNING", "JOB_KIND_SHEAR_TEST")."""
        states = [jobs_pb2.JobState.Value(s) if isinstance(s, str) else s for s in states]
        kinds = [jobs_pb2.JobKind.Value(k) if isinstance(k, str) else k for k in kinds]
        token = ""
        while True:
            r = self._call(self._jobs.ListJobs, jobs_pb2.ListJobsRequest(
                page_size=page_size, page_token=token, states=states, kinds=kinds,
                include_spec=include_spec))
            yield from r.jobs
            token = r.next_page_token
            if not token:
                return

    def cancel(self, name):
        return self._call(self._jobs.CancelJob, jobs_pb2.CancelJobRequest(name=job_name(name)))

    def watch(self, name, force_chain_interval_s=0.0):
        """Iterates over the job's updates until it ends (the last one carries the terminal
        state): JobUpdate(job, progress, force_chains, text). With force_chain_interval_s > 0
        [simulated s] updates carry force-chain snapshots (``force_chain_arrays``)."""
        req = jobs_pb2.WatchJobRequest(name=job_name(name),
                                       force_chain_interval_s=force_chain_interval_s)
        stream = self._jobs.WatchJob(req, metadata=self._metadata)
        try:
            for u in stream:
                fc = u.force_chains if u.HasField("force_chains") else None
                yield JobUpdate(u.job, u.job.progress, fc, progress_text(u.job))
        except grpc.RpcError as e:
            raise error_from_rpc(e) from None
        finally:
            stream.cancel()

    def wait(self, name, on_update=None):
        """Watches the job until it ends and returns the final Job (GetJob: with its spec and
        result); raises JobFailedError when it FAILED or was CANCELLED. ``on_update`` is
        called with each JobUpdate."""
        for u in self.watch(name):
            if on_update is not None:
                on_update(u)
        job = self.get(name)
        if job.state != jobs_pb2.SUCCEEDED:
            raise JobFailedError(job)
        return job

    def fetch(self, name, path, chunk_bytes=0):
        """Downloads the result file of a SUCCEEDED job to ``path`` and returns its SHA-256.
        Resumable: bytes are appended to ``path + ".part"``, and a later call continues from its
        size; the file is renamed to ``path`` only when the whole file's digest matches the
        server's (DigestMismatchError otherwise, and the partial file is removed)."""
        path = os.fspath(path)
        part = path + ".part"
        offset = os.path.getsize(part) if os.path.exists(part) else 0
        expected, total = None, None
        with open(part, "ab") as out:
            req = jobs_pb2.ReadResultRequest(name=job_name(name), read_offset=offset,
                                             read_limit=chunk_bytes)
            try:
                for r in self._jobs.ReadResult(req, metadata=self._metadata):
                    if r.offset != offset:
                        raise GraindemProtocolError(
                            f"ReadResult: chunk at offset {r.offset}, expected {offset}")
                    out.write(r.data)
                    offset += len(r.data)
                    expected, total = r.sha256_hex, r.total_size_bytes
            except grpc.RpcError as e:
                raise error_from_rpc(e) from None
        if expected is None:  # nothing left to read: ask for the digest with an empty read
            job = self.get(name)
            expected, total = job.result.sha256_hex, job.result.size_bytes
        if offset < total:
            return self.fetch(name, path, chunk_bytes)
        digest = _sha256_of(part)
        if digest != expected:
            os.remove(part)
            raise DigestMismatchError(path, expected, digest)
        os.replace(part, path)
        return digest

    def fetch_part(self, name, path, limit_bytes):
        """Downloads only the first ``limit_bytes`` still missing from ``path + ".part"`` (an
        interrupted download, for resuming with ``fetch``); returns the bytes now there."""
        path = os.fspath(path)
        part = path + ".part"
        offset = os.path.getsize(part) if os.path.exists(part) else 0
        req = jobs_pb2.ReadResultRequest(name=job_name(name), read_offset=offset,
                                         read_limit=limit_bytes)
        with open(part, "ab") as out:
            try:
                for r in self._jobs.ReadResult(req, metadata=self._metadata):
                    out.write(r.data)
            except grpc.RpcError as e:
                raise error_from_rpc(e) from None
        return os.path.getsize(part)


class GraindemProtocolError(Exception):
    """The server answered something the API does not allow (a chunk at the wrong offset)."""


def _sha256_of(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()
