"""The modules' former flat names (``mobicoop.simulator`` ...), kept importable.

The layers became folders (``mobicoop.sim.simulator`` ...). A user's ``import
mobicoop.simulator`` or ``from mobicoop.simulator import Simulator`` still works: it gets
the module at its new place (the same module object, so ``isinstance`` and monkeypatching
agree) and a ``DeprecationWarning`` naming that place.
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.machinery
import sys
import warnings

# former name (under mobicoop.) -> place now (under mobicoop.)
MOVED = {
    "linalg": "kernels.linalg",
    "lie": "kernels.lie",
    "chains": "kernels.chains",
    "grasp": "kernels.grasp",
    "platform": "kernels.platform",
    "payload": "kernels.payload",
    "orientation": "kernels.orientation",
    "distribution": "kernels.distribution",
    "arms": "model.arms",
    "description": "model.description",
    "models": "model.models",
    "system": "model.system",
    "mjcf": "model.mjcf",
    "model_errors": "model.model_errors",
    "reachability": "model.reachability",
    "trajectory": "model.trajectory",
    "state": "model.state",
    "catalog": "model.catalog",
    "grasp_model": "model.grasp_model",
    "simulator": "sim.simulator",
    "runlog": "sim.runlog",
    "sensors": "sim.sensors",
    "actuators": "model.actuators",
    "compliance": "sim.compliance",
    "contact": "model.contact",
    "feasibility": "sim.feasibility",
    "results": "record.results",
    "verdict": "record.verdict",
    "provenance": "record.provenance",
    "paper": "studies.paper",
    "sweep": "studies.sweep",
    "bench": "studies.bench",
    "analysis": "studies.analysis",
    "grasp_study": "studies.grasp_study",
    "plotting": "show.plotting",
    "visualization": "show.visualization",
    "_viewer_server": "show._viewer_server",
}


class _Alias(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """Finds ``mobicoop.<former name>`` and loads it as the module at its new place."""

    def find_spec(self, fullname, path=None, target=None):
        pkg, _, name = fullname.partition(".")
        if pkg != "mobicoop" or name not in MOVED:
            return None
        return importlib.machinery.ModuleSpec(fullname, self)

    def create_module(self, spec):
        new = f"mobicoop.{MOVED[spec.name.partition('.')[2]]}"
        warnings.warn(f"{spec.name} moved to {new}; import it from there", DeprecationWarning, stacklevel=2)
        return importlib.import_module(new)

    def exec_module(self, module):  # the module at its new place is already executed
        return None


# names moved out of a module: module -> {name: the module that holds it now}
MOVED_NAMES = {
    "mobicoop.kernels.distribution": dict.fromkeys(
        ("QPSplit", "TorqueAwareSplit", "qp_split"), "mobicoop.kernels.torque_aware"
    ),
    "mobicoop.model.description": dict.fromkeys(("system_urdf", "arm_urdf"), "mobicoop.model.urdf_writer"),
}


def moved_name(module: str, name: str):
    """The object ``name`` that moved out of ``module`` (a module's ``__getattr__`` calls
    this), with a ``DeprecationWarning`` naming its place; AttributeError for any other
    name. The new place is imported by name at first use, so the old module does not
    import it (no import cycle)."""
    new = MOVED_NAMES.get(module, {}).get(name)
    if new is None:
        raise AttributeError(f"module {module!r} has no attribute {name!r}")
    warnings.warn(f"{module}.{name} moved to {new}.{name}", DeprecationWarning, stacklevel=3)
    return getattr(importlib.import_module(new), name)


def install() -> None:
    """Puts the alias finder on ``sys.meta_path`` once."""
    if not any(isinstance(f, _Alias) for f in sys.meta_path):
        sys.meta_path.append(_Alias())
