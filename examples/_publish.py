"""What every example ends with: its figure and its table written into the output folder, the table printed."""

from __future__ import annotations

from pathlib import Path
from typing import Any


def publish(out: Path, name: str, fig: Any, table: list[str] | None = None) -> None:
    """`fig` as OUT/<name>.png, and the markdown `table` lines (if any) as OUT/<name>.md and on stdout."""
    fig.tight_layout()
    out.mkdir(parents=True, exist_ok=True)
    fig.savefig(out / f"{name}.png")
    if table:
        (out / f"{name}.md").write_text("\n".join(table) + "\n")
        print("\n".join(table))
