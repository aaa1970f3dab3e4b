"""caplan's exceptions, defined in the compiled core and re-exported here.

``CaplanError`` subclasses ``ValueError``; under it ``InvalidMapError`` (a map that is
empty, not 2-D or holds a value other than 0/1/2), ``EndpointError`` (a start or goal
outside the map or on a wall/obstacle) and ``ParameterError`` (an option out of its
range: an unknown variant, a cost that is not positive and finite, …).
"""

from caplan._core import CaplanError, EndpointError, InvalidMapError, ParameterError

__all__ = ["CaplanError", "EndpointError", "InvalidMapError", "ParameterError"]
