"""MJCF assets: the field, the golf ball and the two robot kinds.

Each file is self-contained MJCF; :mod:`keepout.sim.world` composes them with
``dm_control.mjcf``. The robot files are also the single source of each kind's wheel
geometry and limits (read by :mod:`keepout.sim.robots`), so the numbers live in one place.
"""

from __future__ import annotations

from pathlib import Path

ASSETS_DIR = Path(__file__).resolve().parent
FIELD_XML = ASSETS_DIR / "field.xml"
BALL_XML = ASSETS_DIR / "ball.xml"


def robot_xml(kind: str) -> Path:
    """Path of the MJCF file of one robot kind (no check that the kind exists)."""
    return ASSETS_DIR / f"{kind}.xml"
