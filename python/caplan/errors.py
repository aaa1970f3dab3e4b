"""caplan's exceptions, defined in the compiled core and re-exported here.

``CaplanError`` subclasses ``ValueError``; ``InvalidMapError`` (a map that is empty,
not 2-D or holds a value other than 0/1/2), ``EndpointError`` (a start or goal outside
the map or on a wall/obstacle) and ``ConvergenceError`` subclass ``CaplanError``.
"""

from caplan._core import CaplanError, ConvergenceError, EndpointError, InvalidMapError

__all__ = ["CaplanError", "ConvergenceError", "EndpointError", "InvalidMapError"]
