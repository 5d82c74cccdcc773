"""graindem: a Python client of the graindemd service (graindem.v1 gRPC API) and readers of its
result files. See docs/python.md."""

from graindem._version import API_VERSION, __version__
from graindem.client import (TERMINAL_STATES, Client, JobUpdate, Templates, force_chain_arrays,
                             job_name, job_spec, template_name)
from graindem.errors import (AlreadyExistsError, DigestMismatchError, FailedPreconditionError,
                             GraindemError, InvalidArgumentError, JobFailedError, NotFoundError,
                             OutOfRangeError, ResourceExhaustedError, UnauthenticatedError,
                             UnavailableError)
from graindem.progress import duration_text, lab_progress_text, progress_text
from graindem.results import (Campaign, RunFile, ShearResult, Snapshot, Specimen, Template,
                              TemplateLibrary, read_campaign, read_result, read_run_file,
                              read_shear_result, read_specimen, read_template_library)
from graindem.v1 import jobs_pb2, scene_pb2, templates_pb2

__all__ = [n for n in dir() if not n.startswith("_")]
