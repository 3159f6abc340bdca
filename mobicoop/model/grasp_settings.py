"""The grasp settings of a system description, and how they combine with a run's.

A system description (``metadata["system"]`` of a result, the ``system`` entry of an
``.npz`` log, or a JSON file read by :func:`mobicoop.model.catalog.system_from_file`)
may carry a ``"grasp"`` section::

    {"arm": "puma560", "n_arms": 2,
     "grasp": {"model": "compliant", "stiffness": [3.2e6, 3.2e6, 9.6e6, 1.1e4, 1.1e4, 1920],
               "damping": 200.0}}

Its keys are those of :meth:`GraspSpec.as_dict <mobicoop.model.grasp_model.GraspSpec.as_dict>`
(``model``, ``stiffness`` and ``damping`` per grasp-frame axis x, y, z, rx, ry, rz in
N/m, N m/rad and N s/m, N m s/rad (one number: all six), ``friction``, ``pad_m`` [m],
``preload_N`` [N]); any other key, or a bad value, is refused with one
:class:`~mobicoop.exceptions.ConfigurationError` that names it.

The rule that combines the description's grasp with a run's settings
(:class:`mobicoop.config.ScenarioConfig` fields ``grasp``, ``grasp_stiffness``,
``grasp_damping``, ``grasp_friction``, ``grasp_preload_N``, or the CLI's ``--grasp*``
flags), :func:`combine_grasp`: a setting at its default value (in the configuration or in
the description) is unset; a setting set on one side only is taken from that side; set on
both sides to different values is a conflict, refused with a ConfigurationError naming
both values. (So neither side can *force* a default over the other's non-default value:
a configuration's ``grasp="rigid"`` does not override a description's ``"compliant"``.)
"""

from __future__ import annotations

import math
from dataclasses import fields

from ..exceptions import ConfigurationError
from .grasp_model import GraspSpec

__all__ = ["GRASP_SECTION_KEYS", "CONFIG_FIELDS", "grasp_from_section", "combine_grasp", "grasp_config"]

#: The keys of a description's ``"grasp"`` section (the fields of GraspSpec).
GRASP_SECTION_KEYS = tuple(f.name for f in fields(GraspSpec))
#: GraspSpec field of each ScenarioConfig grasp field.
CONFIG_FIELDS = {
    "grasp": "model",
    "grasp_stiffness": "stiffness",
    "grasp_damping": "damping",
    "grasp_friction": "friction",
    "grasp_preload_N": "preload_N",
}


def _checked_numbers(key: str, value) -> None:
    """Refuse strings, booleans and nested lists where numbers belong (GraspSpec would
    read "1e6" as a number)."""
    items = value if isinstance(value, list | tuple) else [value]
    for v in items:
        if isinstance(v, bool) or not isinstance(v, int | float):
            raise ConfigurationError(
                f"the system description's grasp {key} must be numbers, got {str(value)[:80]!r}"
            )


def grasp_from_section(section) -> GraspSpec | None:
    """The :class:`~mobicoop.model.grasp_model.GraspSpec` of a description's ``"grasp"``
    section (None: no section).

    Raises:
        ConfigurationError: not a JSON object, an unknown key (the valid ones named), a
            value of the wrong type, length or sign, NaN or infinity, a misspelt model.
    """
    if section is None:
        return None
    if not isinstance(section, dict):
        raise ConfigurationError(
            f"the system description's grasp section must be an object with keys "
            f"{list(GRASP_SECTION_KEYS)}, got {type(section).__name__}"
        )
    unknown = sorted(str(k) for k in section if k not in GRASP_SECTION_KEYS)
    if unknown:
        raise ConfigurationError(
            f"unknown keys {unknown} in the system description's grasp section; "
            f"valid keys: {list(GRASP_SECTION_KEYS)}"
        )
    for key in ("stiffness", "damping", "friction", "pad_m", "preload_N"):
        if key in section and section[key] is not None:
            _checked_numbers(key, section[key])
    try:
        return GraspSpec.from_dict(dict(section)) if section else GraspSpec()
    except ConfigurationError as exc:
        raise ConfigurationError(f"the system description's grasp section: {exc}") from None


def _same(a, b) -> bool:
    if isinstance(a, tuple) and isinstance(b, tuple):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    return a == b or (isinstance(a, float) and isinstance(b, float) and math.isclose(a, b, rel_tol=1e-15))


def combine_grasp(configured: GraspSpec, described: GraspSpec | None) -> GraspSpec:
    """The grasp of a run from its configuration's and its system description's (module
    docstring: a default is unset, one side set wins, both set and different refused).

    Args:
        configured: The configuration's grasp (:attr:`mobicoop.config.ScenarioConfig.grasp_spec`).
        described: The system description's (``SystemSpec.grasp``; None: none given).
    """
    if described is None:
        return configured
    default = GraspSpec()
    out = {}
    for name in GRASP_SECTION_KEYS:
        c, d, base = getattr(configured, name), getattr(described, name), getattr(default, name)
        c_set, d_set = not _same(c, base), not _same(d, base)
        if c_set and d_set and not _same(c, d):
            cfg_name = next((k for k, v in CONFIG_FIELDS.items() if v == name), name)
            raise ConfigurationError(
                f"the configuration's {cfg_name}={c!r} conflicts with the system description's "
                f"grasp {name}={d!r}; give one, or the same value in both"
            )
        out[name] = d if d_set else c
    return GraspSpec(**out)


def grasp_config(grasp: GraspSpec, described: GraspSpec | None = None) -> dict:
    """The ScenarioConfig grasp fields that give ``grasp`` on a system describing none
    (nothing when the system describes none either: the configuration's own fields hold)."""
    if described is None:
        return {}
    return {
        k: (list(v) if isinstance(v, tuple) else v)
        for k, v in ((c, getattr(grasp, g)) for c, g in CONFIG_FIELDS.items())
    }
