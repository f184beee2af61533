"""kanesim: multibody equations of motion by Kane's method and a code-generated simulator.

Load a model (the `.mdl` language of docs/LANGUAGE.md) with :func:`load` or
:meth:`Model.from_text`, then evaluate it (:meth:`Model.rhs`, :meth:`Model.rhs_batch`,
:meth:`Model.mass_matrix`, :meth:`Model.forcing`), simulate it (:meth:`Model.simulate`),
analyse it (:meth:`Model.equilibrium`, :meth:`Model.linearize`, :meth:`Model.modes`) or
print its equations (:meth:`Model.equations`). ANFIS training and evaluation are in
:mod:`kanesim.anfis`. The reference is docs/PYTHON.md.

A model whose text is one of :func:`compiled_models` runs through the Rust code generated
for it when this module was built; any other text runs through the interpreter, which
derives the same equations when the model is loaded.
"""

from ._native import (
    EvaluationError,
    Equilibrium,
    LinearModel,
    Mode,
    Model,
    ModelError,
    Result,
    SimulationError,
    __version__,
    compiled_models,
    load,
)
from . import anfis

__all__ = [
    "EvaluationError",
    "Equilibrium",
    "LinearModel",
    "Mode",
    "Model",
    "ModelError",
    "Result",
    "SimulationError",
    "__version__",
    "anfis",
    "compiled_models",
    "load",
]
