"""Regenerate the shipped URDFs in ``models/urdf/`` from their typed descriptions.

Run ``python -m mobicoop.model.models`` from a checkout; a test checks the committed files
equal the generator's output.
"""

from __future__ import annotations

import sys
from pathlib import Path

from .description import default_spec
from .urdf_writer import arm_urdf, system_urdf

__all__ = ["generated_urdfs", "write_urdfs"]


def generated_urdfs() -> dict[str, str]:
    """File name -> URDF text of every shipped model."""
    return {
        "puma560.urdf": arm_urdf("puma560"),
        "mobile_dual_puma560.urdf": system_urdf(default_spec("puma560", 2)),
    }


def write_urdfs(folder: Path) -> list[Path]:
    folder.mkdir(parents=True, exist_ok=True)
    out = []
    for name, text in generated_urdfs().items():
        path = folder / name
        path.write_text(text)
        out.append(path)
    return out


if __name__ == "__main__":  # pragma: no cover
    root = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).parents[2] / "models/urdf"
    for p in write_urdfs(root):
        print(p)
