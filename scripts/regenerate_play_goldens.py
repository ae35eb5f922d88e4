"""Rewrite tests/soccer/golden/*.txt: the parsed form (``Play.describe``) of every shipped
play. Run after a deliberate change to the parser or the printer, then review the diff."""

from __future__ import annotations

from pathlib import Path

from keepout.atomic import write_text_atomic
from keepout.soccer.play_language import parse_bytes

ROOT = Path(__file__).resolve().parents[1]
PLAYS = ROOT / "keepout" / "soccer" / "plays"
GOLDEN = ROOT / "tests" / "soccer" / "golden"


def golden_text(path: Path) -> str:
    """The golden form of one play file: parsed under its bare file name."""
    return parse_bytes(path.read_bytes(), path.name).describe()


def main() -> None:
    for path in sorted(PLAYS.rglob("*.play")):  # the Table 7.7 folders too
        target = GOLDEN / f"{path.stem}.txt"
        write_text_atomic(target, golden_text(path))
        print(f"wrote {target.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
