"""torvib: torsional vibration of geared drivetrains.

The pipeline, one function a stage::

    model = torvib.load("examples/mill-side-drive.yaml")   # file -> Model
    system = torvib.assemble(model)                           # Model -> M, K, elements
    modes = torvib.modal(system)                              # -> eigenfrequencies, shapes
    speeds = torvib.kinematics(system)                        # -> speeds, mesh frequencies
    check = torvib.resonance(model)                           # -> separation margins
    sens = torvib.sensitivity(modes)                          # -> df/dp, relative
    tuned = torvib.tune(model, vary={...})                    # -> tuned parameters, verdict
    forced = torvib.response(model)                           # -> vibratory torques, checks
    run = torvib.transient(model)                             # -> start-up peaks, fatigue

The stages live in subpackages, each importing only those below it: :mod:`torvib.model`,
:mod:`torvib.fe`, :mod:`torvib.analysis`, :mod:`torvib.sensitivities`, :mod:`torvib.tuning`,
:mod:`torvib.forced`, then :mod:`torvib.plot`, :mod:`torvib.report` (``torvib.train_drawing``,
``torvib.html_report``) and :mod:`torvib.cli`.
"""

import lazy_loader as _lazy

# Each name is imported on first use, from the module the stub __init__.pyi names: `import
# torvib` costs next to nothing, and a command loads only the stages it runs.
_stub_getattr, __dir__, _names = _lazy.attach_stub(__name__, __file__)
__all__ = [*_names, "__version__"]


def __getattr__(name: str):
    """A public name, imported on first use; ``__version__``, looked up on first use (the
    lookup scans the installed packages)."""
    if name != "__version__":
        return _stub_getattr(name)
    from importlib.metadata import PackageNotFoundError, version

    try:
        value = version("torvib")
    except PackageNotFoundError:  # running from a source tree that was never installed
        value = "0+unknown"
    globals()["__version__"] = value
    return value
