"""Exception classes of lampyr: one per kind of failure, each also a builtin error."""


class LampyrError(Exception):
    """Base class of every error raised by lampyr."""


class MeshError(LampyrError, ValueError):
    """A mesh file or a mesh array is malformed; the message names the file and the element."""


class FileError(LampyrError, OSError):
    """A file could not be read or written."""


class ParameterError(LampyrError, ValueError):
    """A parameter is out of its domain."""


class PhotometryError(LampyrError, ValueError):
    """An IES or EULUMDAT file is malformed; the message names the file and the line."""


class SceneError(LampyrError, ValueError):
    """A scene file is malformed or names something that cannot be built; the message names the
    file, the line and the key."""


__all__ = ["LampyrError", "MeshError", "FileError", "ParameterError", "PhotometryError", "SceneError"]
