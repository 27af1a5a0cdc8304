"""Keep the generated parts of ``interface/VARIABLES.md`` in step with the variable tables.

The file has hand-written prose around three tables, each between two marker lines: the aerofoil's
(:data:`BEGIN` … :data:`END`), the typical section's (:data:`SECTION_BEGIN` … :data:`SECTION_END`) and
the flexible plate's (:data:`PLATE_BEGIN` … :data:`PLATE_END`).
:func:`write_variables_md` replaces what lies between each pair by
:func:`ldvm_cosim.fmu.aero.variables.markdown_table` of that table, and :func:`variables_md_is_current`
tells whether the file already holds them all (a test checks this).
"""

from __future__ import annotations

from pathlib import Path

from .aero.variables import markdown_table

__all__ = ["BEGIN", "END", "SECTION_BEGIN", "SECTION_END", "PLATE_BEGIN", "PLATE_END", "write_variables_md", "variables_md_is_current",
           "variables_md_path"]

BEGIN = "<!-- BEGIN GENERATED TABLE (ldvm-cosim fmu variables --write) -->"
END = "<!-- END GENERATED TABLE -->"
SECTION_BEGIN = "<!-- BEGIN GENERATED SECTION TABLE (ldvm-cosim fmu variables --write) -->"
SECTION_END = "<!-- END GENERATED SECTION TABLE -->"
PLATE_BEGIN = "<!-- BEGIN GENERATED PLATE TABLE (ldvm-cosim fmu variables --write) -->"
PLATE_END = "<!-- END GENERATED PLATE TABLE -->"


def _tables():
    """(begin marker, end marker, generated table) of the aerofoil's and the section's variables."""
    from .plate.variables import VARIABLES as PLATE_VARIABLES
    from .section.variables import VARIABLES as SECTION_VARIABLES

    return ((BEGIN, END, markdown_table()), (SECTION_BEGIN, SECTION_END, markdown_table(SECTION_VARIABLES)),
            (PLATE_BEGIN, PLATE_END, markdown_table(PLATE_VARIABLES)))


def variables_md_path() -> Path:
    """The source tree's ``interface/VARIABLES.md``."""
    from .build import interface_dir

    return interface_dir() / "VARIABLES.md"


def _split(text: str, begin: str = BEGIN, end: str = END) -> tuple[str, str, str]:
    """(head, table, tail) of ``text`` around the ``begin`` … ``end`` markers.

    ``ValueError`` if the markers are missing.
    """
    try:
        head, rest = text.split(begin + "\n", 1)
        table, tail = rest.split(end, 1)
    except ValueError:
        raise ValueError(f"VARIABLES.md: the markers {begin!r} and {end!r} are missing") from None
    return head, table, tail


def write_variables_md(path: Path | None = None) -> Path:
    """Rewrite every generated table of ``path`` (default ``interface/VARIABLES.md``).

    Parameters
    ----------
    path : Path, optional
        The file.

    Returns
    -------
    Path
        The file written.

    Raises
    ------
    ValueError
        If a pair of markers is missing.
    """
    path = Path(path) if path is not None else variables_md_path()
    text = path.read_text(encoding="utf-8")
    for begin, end, table in _tables():
        head, _, tail = _split(text, begin, end)
        text = head + begin + "\n" + table + end + tail
    path.write_text(text, encoding="utf-8")
    return path


def variables_md_is_current(path: Path | None = None) -> bool:
    """True if every generated table of ``path`` match the variable tables.

    Parameters
    ----------
    path : Path, optional
        The file; default ``interface/VARIABLES.md``.

    Returns
    -------
    bool
        Whether every table is current.

    Raises
    ------
    ValueError
        If a pair of markers is missing.
    """
    path = Path(path) if path is not None else variables_md_path()
    text = path.read_text(encoding="utf-8")
    return all(_split(text, begin, end)[1] == table for begin, end, table in _tables())
