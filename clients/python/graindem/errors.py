"""Exceptions raised by the graindem client: a failed call carries its gRPC status code, the
server's message and the request field the message names (graindemd starts the message of a
refused request with the field's path, e.g. ``spec.shear_test.shear.max_shear_ratio = 1.5 is
outside the allowed range (0, 1)``)."""

import re

import grpc

# A field path at the start of a server message: "spec.campaign.normal_stresses_pa[2]",
# "request_id", "name" — followed by ": " or " = ".
_FIELD = re.compile(r"^([a-z_][a-z0-9_]*(?:\[\d+\])?(?:\.[a-z_][a-z0-9_]*(?:\[\d+\])?)*)(?::| =)")


def field_of_message(message):
    """The request field a graindemd error message starts with, or None."""
    m = _FIELD.match(message or "")
    return m.group(1) if m else None


class GraindemError(Exception):
    """A call to graindemd failed. ``code`` is a ``grpc.StatusCode``, ``message`` the server's
    text, ``field`` the request field it names (None when it names none)."""

    def __init__(self, code, message, field=None):
        self.code = code
        self.message = message
        self.field = field if field is not None else field_of_message(message)
        super().__init__(f"{code.name}: {message}")


class InvalidArgumentError(GraindemError):
    """INVALID_ARGUMENT: a field is malformed or out of its range (``field`` names it)."""


class NotFoundError(GraindemError):
    """NOT_FOUND: no such job or template."""


class AlreadyExistsError(GraindemError):
    """ALREADY_EXISTS: the job or template id is taken."""


class FailedPreconditionError(GraindemError):
    """FAILED_PRECONDITION: e.g. reading the result of a job that has not SUCCEEDED."""


class OutOfRangeError(GraindemError):
    """OUT_OF_RANGE: e.g. a read offset beyond the result file."""


class ResourceExhaustedError(GraindemError):
    """RESOURCE_EXHAUSTED: the queue is full, or a request is too large."""


class UnauthenticatedError(GraindemError):
    """UNAUTHENTICATED: missing or wrong bearer token."""


class UnavailableError(GraindemError):
    """UNAVAILABLE: the server is not reachable or is draining."""


class JobFailedError(GraindemError):
    """A job ended FAILED or CANCELLED (``Client.wait``); ``job`` is its final Job message and
    ``code`` the code of ``job.error``."""

    def __init__(self, job):
        code = _code_from_int(job.error.code) if job.error.code else grpc.StatusCode.UNKNOWN
        self.job = job
        super().__init__(code, job.error.message or "job ended " + _state_name(job.state))


class DigestMismatchError(Exception):
    """A fetched result file's SHA-256 is not the digest the server announced."""

    def __init__(self, path, expected, actual):
        self.path, self.expected, self.actual = path, expected, actual
        super().__init__(f"{path}: SHA-256 {actual} differs from the server's {expected}; "
                         "the partial file was removed, fetch again")


_BY_CODE = {
    grpc.StatusCode.INVALID_ARGUMENT: InvalidArgumentError,
    grpc.StatusCode.NOT_FOUND: NotFoundError,
    grpc.StatusCode.ALREADY_EXISTS: AlreadyExistsError,
    grpc.StatusCode.FAILED_PRECONDITION: FailedPreconditionError,
    grpc.StatusCode.OUT_OF_RANGE: OutOfRangeError,
    grpc.StatusCode.RESOURCE_EXHAUSTED: ResourceExhaustedError,
    grpc.StatusCode.UNAUTHENTICATED: UnauthenticatedError,
    grpc.StatusCode.UNAVAILABLE: UnavailableError,
}


def _code_from_int(value):
    for c in grpc.StatusCode:
        if c.value[0] == value:
            return c
    return grpc.StatusCode.UNKNOWN


def _state_name(state):
    from graindem.v1 import jobs_pb2
    return jobs_pb2.JobState.Name(state)


def error_from_rpc(e):
    """The GraindemError subclass for a grpc.RpcError."""
    code = e.code() if hasattr(e, "code") else grpc.StatusCode.UNKNOWN
    message = e.details() if hasattr(e, "details") else str(e)
    return _BY_CODE.get(code, GraindemError)(code, message or "")
