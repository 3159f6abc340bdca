"""The named systems, built once per process: the shipped two-PUMA system and the standard
layout for any arm and number of arms (:func:`mobicoop.model.system.load_system`), cached, and
the system a result's metadata describes.

Below the scenario, the simulator and the results in the layers: each of them reaches the
systems here without reaching one another.
"""

from __future__ import annotations

from dataclasses import replace
from functools import lru_cache

from .system import System, load_system

__all__ = ["default_system", "cached_system", "system_from_description", "system_from_file", "with_grasp"]


@lru_cache(maxsize=4)
def default_system() -> System:
    """The shipped two-PUMA system (cached)."""
    return load_system()


@lru_cache(maxsize=8)
def cached_system(arm="puma560", n_arms: int | None = 2) -> System:
    """The standard layout for an arm model (a name, "name1,name2" or a tuple of names for
    mixed arms) and L (None: 2, or the number of arms named); cached, the shipped one for
    two PUMAs."""
    if arm == "puma560" and n_arms in (None, 2):
        return default_system()
    return load_system(arm, n_arms)


def system_from_description(desc: dict) -> System:
    """The system of a result's ``metadata["system"]`` (default: the shipped one).

    The description is checked before anything is built (known arm names, 1 <= L <=
    :data:`~mobicoop.model.description.MAX_ARMS`): :class:`ConfigurationError` otherwise (an
    edited file asking for 1000 arms is refused, not built)."""
    from ..exceptions import ConfigurationError
    from .arms import ARM_NAMES
    from .description import MAX_ARMS

    if not isinstance(desc, dict):
        raise ConfigurationError(f"a system description must be a dict, got {type(desc).__name__}")
    arm = desc.get("arm", "puma560")
    if isinstance(arm, list):
        arm = tuple(arm)
    names = arm.split(",") if isinstance(arm, str) else arm
    if not isinstance(names, tuple | list) or not names or any(a not in ARM_NAMES for a in names):
        raise ConfigurationError(
            f"the system description names unknown arms {str(arm)[:80]!r}; valid choices: {list(ARM_NAMES)}"
        )
    n = desc.get("n_arms")
    if n is not None and (isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= MAX_ARMS):
        raise ConfigurationError(
            f"the system description's n_arms must be an integer in [1, {MAX_ARMS}], got {str(n)[:40]!r}"
        )
    from .grasp_settings import GRASP_SECTION_KEYS, grasp_from_section

    known = {"arm", "n_arms", "arm_dofs", "name", "custom", "grasp"}
    unknown = sorted(str(k) for k in desc if k not in known)
    if unknown:
        raise ConfigurationError(
            f"unknown keys {unknown} in the system description; valid keys: {sorted(known)} "
            f"(grasp: {list(GRASP_SECTION_KEYS)})"
        )
    return _described(arm, n, grasp_from_section(desc.get("grasp")))


@lru_cache(maxsize=8)
def _described(arm, n_arms, grasp) -> System:
    return with_grasp(cached_system(arm, n_arms), grasp)


def with_grasp(system: System, grasp) -> System:
    """``system`` describing the grasp settings ``grasp`` (a GraspSpec; None: ``system``
    itself); the same model, URDF and q0 (the grasps are not in the URDF)."""
    if grasp is None or grasp == system.spec.grasp:
        return system
    return replace(system, spec=replace(system.spec, grasp=grasp))


def system_from_file(path) -> System:
    """The system of a JSON system-description file (the format of a result's
    ``metadata["system"]``: ``arm``, ``n_arms``, an optional ``grasp`` section,
    :mod:`mobicoop.model.grasp_settings`).

    Raises:
        ConfigurationError: the file is unreadable, not JSON, or describes no valid system.
    """
    import json
    from pathlib import Path

    from ..exceptions import ConfigurationError

    try:
        desc = json.loads(Path(path).read_text())
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigurationError(f"cannot read the system description {str(path)!r}: {exc}") from None
    except ValueError as exc:
        raise ConfigurationError(f"the system description {str(path)!r} is not valid JSON: {exc}") from None
    return system_from_description(desc)
