"""ANFIS (Jang's adaptive-network-based fuzzy inference system) on numpy arrays.

:func:`train` fits a first- or zero-order Takagi-Sugeno system to samples ``x`` (one row
per sample, one column per input) and ``y`` with Jang's hybrid rule, exactly as
``kanesim anfis train``; :func:`evaluate` (or :meth:`Fis.predict`) gives its output on new
rows, as ``kanesim anfis eval``; :func:`load` reads a system that command wrote. The method
is described in docs/ANFIS.md.
"""

from ._native import anfis_evaluate as evaluate
from ._native import anfis_load as load
from ._native import anfis_train as train
from ._native import Fis

__all__ = ["Fis", "evaluate", "load", "train"]
