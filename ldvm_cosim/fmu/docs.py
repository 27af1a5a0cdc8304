"""Keep the generated part of ``interface/VARIABLES.md`` in step with the variable table.

The file has hand-written prose around a table between two marker lines; :func:`write_variables_md`
replaces what lies between them by :func:`ldvm_cosim.fmu.variables.markdown_table`, and
:func:`variables_md_is_current` tells whether the file already holds it (a test checks this).
"""

from __future__ import annotations

from pathlib import Path

from .variables import markdown_table

__all__ = ["BEGIN", "END", "write_variables_md", "variables_md_is_current", "variables_md_path"]

BEGIN = "<!-- BEGIN GENERATED TABLE (ldvm-cosim fmu variables --write) -->"
END = "<!-- END GENERATED TABLE -->"


def variables_md_path() -> Path:
    from .build import interface_dir

    return interface_dir() / "VARIABLES.md"


def _split(text: str) -> tuple[str, str, str]:
    try:
        head, rest = text.split(BEGIN + "\n", 1)
        table, tail = rest.split(END, 1)
    except ValueError:
        raise ValueError(f"VARIABLES.md: the markers {BEGIN!r} and {END!r} are missing") from None
    return head, table, tail


def write_variables_md(path: Path | None = None) -> Path:
    path = Path(path) if path is not None else variables_md_path()
    head, _, tail = _split(path.read_text(encoding="utf-8"))
    path.write_text(head + BEGIN + "\n" + markdown_table() + END + tail, encoding="utf-8")
    return path


def variables_md_is_current(path: Path | None = None) -> bool:
    path = Path(path) if path is not None else variables_md_path()
    _, table, _ = _split(path.read_text(encoding="utf-8"))
    return table == markdown_table()
