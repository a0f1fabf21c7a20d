"""Checks of a model's values and references, for file and Python-built models alike.

The input pipeline's last step (file -> data -> Model -> validated): :func:`validate` runs
the checks of :mod:`torvib.model._validation`, the layout first (remembered per layout),
then the values section by section.
"""

from __future__ import annotations

from ._nodes import Nodes
from ._types import Model
from ._validation._layout import layout
from ._validation._loads import check_loads
from ._validation._meshes import check_meshes
from ._validation._parts import check_discrete, check_shafts
from ._validation._power import check_power, check_speeds
from ._validation._settings import check_damping, check_resonance, check_tuning
from ._validation._transient import check_transient_values


def validate(model: Model) -> Nodes:
    """Check every value and reference of a model; return its node numbering.

    The checks of the layout (names, references) are remembered for the last few layouts,
    so that re-analysis of a model with new parameter values checks only the values.
    :func:`torvib.load` validates the model it reads; a model built in Python
    (:func:`torvib.model_from_dict`, the dataclasses, :func:`dataclasses.replace`) is checked
    here.

    Parameters
    ----------
    model : Model
        The model to check (its values in SI, speeds in rpm).

    Returns
    -------
    Nodes
        The numbering of its degrees of freedom: ``labels`` (one per DOF, ``"input.3"``,
        ``"motor"``), ``index`` (node reference -> DOF), ``shaft_offsets`` (shaft -> its
        node 0's DOF) and ``stations``; ``resolve(ref)`` gives the DOF of a reference.

    Raises
    ------
    ModelError
        The first problem found, with its key path.

    Examples
    --------
    >>> import dataclasses
    >>> model = torvib.load("examples/mill-side-drive.yaml")
    >>> nodes = torvib.validate(model)
    >>> nodes.n_dof, nodes.labels[0]
    (54, 'input.0')
    >>> slack = dataclasses.replace(model.springs["pencoflex"], stiffness=-1.0)
    >>> bad = dataclasses.replace(model, springs={**model.springs, "pencoflex": slack})
    >>> torvib.validate(bad)
    Traceback (most recent call last):
    ...
    torvib.errors.ModelError: key 'springs.pencoflex.stiffness': stiffness must be positive, got -1
    """
    nodes = layout(model)
    check_shafts(model)
    check_discrete(model)
    check_meshes(model)
    check_speeds(model)
    check_resonance(model)
    check_tuning(model)
    check_damping(model)
    check_power(model, nodes)
    check_loads(model, nodes)
    check_transient_values(model, nodes)
    return nodes
