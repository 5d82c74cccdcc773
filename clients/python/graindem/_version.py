"""Package version. The major number is the API version the stubs are generated from
(proto/graindem/v1 → 1); minor and patch count changes of this package within that API."""

API_VERSION = "graindem.v1"
__version__ = "1.0.0"
