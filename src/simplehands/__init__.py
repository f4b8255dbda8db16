"""simplehands: design, analyse and simulate simple robot hands.

Layers (import only downward): ``geometry`` -> ``hands`` -> ``stability`` | ``sim``
-> ``tables`` -> ``localize`` -> ``tasks`` -> ``plots`` -> ``cli``.
"""

from simplehands.errors import ParameterError, SimpleHandsError

__version__ = "0.1.0"

__all__ = ["ParameterError", "SimpleHandsError", "__version__"]
