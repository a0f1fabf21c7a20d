"""The options of the sensitivity stage and their defaults: constants only, importing nothing,
so that the command line can offer them without loading the stage."""

METHODS = ("analytic", "forward", "central", "complex-step")
"""Ways to compute the derivatives: eq. 23-25, or forward (eq. 18), central differences, the
complex step."""

DEFAULT_STEP = {"forward": 1e-6, "central": 1e-4, "complex-step": 1e-20}
"""Relative parameter step of each numerical method (Delta p = step |p|, or step where p=0).

The eigenvalues carry a relative round-off error e of about 1e-12 (eps times the spread of
the model's eigenvalues), so the total error of a difference is smallest near e^(1/2) for
forward and e^(1/3) for central differences (truncation O(step), O(step^2)); the complex
step subtracts nothing and takes any tiny step.
"""

CLUSTER_TOL = 1e-3
"""Default relative frequency gap below which neighbouring modes form a cluster."""
