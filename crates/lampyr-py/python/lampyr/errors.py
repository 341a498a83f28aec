"""Exception classes of lampyr: one per kind of failure, each also a builtin error.

Every message is the engine's and names the input at fault: the file and line of a mesh or
photometric file, the file, line and key of a scene file, or the parameter and its limit.
"""


class LampyrError(Exception):
    """Base class of every error raised by lampyr."""


class MeshError(LampyrError, ValueError):
    """A mesh file or a mesh array is malformed; the message names the file and the element."""


class FileError(LampyrError, OSError):
    """A file could not be read or written; the message names the file and the system's error."""


class ParameterError(LampyrError, ValueError):
    """A parameter is out of its domain; the message names it and its limits."""


class PhotometryError(LampyrError, ValueError):
    """An IES or EULUMDAT file is malformed; the message names the file and the line."""


class SceneError(LampyrError, ValueError):
    """A scene file is malformed or names something that cannot be built; the message names the
    file, the line and the key."""


class SolverError(LampyrError, RuntimeError):
    """An iterative solve did not converge within its iterations (the radiosity of a lamp whose
    reflectance + transmittance is near 1, or too few iterations for the tolerance)."""


class DeviceError(LampyrError, RuntimeError):
    """The graphics device is missing, lacks what the GPU back end needs, or failed."""


class InternalError(LampyrError, RuntimeError):
    """The engine failed where it should not: a bug, worth reporting with the input that caused it."""


__all__ = [
    "LampyrError",
    "MeshError",
    "FileError",
    "ParameterError",
    "PhotometryError",
    "SceneError",
    "SolverError",
    "DeviceError",
    "InternalError",
]
