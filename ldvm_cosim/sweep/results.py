"""The sweep's results: a tidy table (one run per row, one quantity per column), CSV or Parquet.

* :class:`ResultsTable` — named numpy columns (float64 for numbers, with NaN for missing values;
  bool; object for text), with ``where`` filters and ``unique`` for the plotting.
* :func:`read_results` — read a table (``.csv``, or ``.parquet`` with pyarrow), including the
  journal of an unfinished Parquet sweep.
* :class:`ResultsWriter` — append rows as runs finish. A ``.csv`` table is appended to and flushed
  after every row, so a killed sweep loses nothing that had finished; a ``.parquet`` table is
  journalled to ``<name>.parquet.journal.csv`` during the run and written whole when it closes.
  The set of finished keys (``done_keys``) is what makes a sweep resumable.
"""

from __future__ import annotations

import csv
import math
import os
from pathlib import Path

import numpy as np

__all__ = ["ResultsTable", "ResultsWriter", "read_results", "parquet_available", "journal_path",
           "default_results_path"]

FIRST_COLUMNS = ("key", "status", "error")


def parquet_available() -> bool:
    """Whether pyarrow (with pyarrow.parquet) can be imported."""
    try:
        import pyarrow  # noqa: F401
        import pyarrow.parquet  # noqa: F401
    except ImportError:
        return False
    return True


def default_results_path(sweep_name: str, directory: str | Path = ".") -> Path:
    """``<sweep>.results.parquet`` if pyarrow is installed, else ``<sweep>.results.csv``.

    Parameters
    ----------
    sweep_name : str
        The sweep's name.
    directory : str or Path, optional
        The folder of the table.

    Returns
    -------
    Path
        The table's path.
    """
    suffix = ".parquet" if parquet_available() else ".csv"
    return Path(directory) / f"{sweep_name}.results{suffix}"


def journal_path(path: Path) -> Path:
    """The journal of a Parquet table during a sweep: ``<name>.journal.csv`` beside it."""
    return path.with_name(path.name + ".journal.csv")


def _kind(path: Path) -> str:
    """The table's format by its suffix: "csv" or "parquet" (``.parquet``, ``.pq``).

    Raises
    ------
    ValueError
        For any other suffix.
    """
    suffix = path.suffix.lower()
    if suffix == ".csv":
        return "csv"
    if suffix in (".parquet", ".pq"):
        return "parquet"
    raise ValueError(f"results table {str(path)!r}: the suffix must be .csv or .parquet")


def _is_bool(v) -> bool:
    """Whether ``v`` is a Python or numpy boolean."""
    return isinstance(v, (bool, np.bool_))


def _column(values: list) -> np.ndarray:
    """One column from Python values (None for missing).

    float64 (NaN for missing), bool, or object (text, or booleans with gaps: None for missing).
    """
    present = [v for v in values if v is not None]
    if present and all(_is_bool(v) for v in present):
        if len(present) == len(values):
            return np.array(values, dtype=bool)
        out = np.empty(len(values), dtype=object)
        out[:] = [None if v is None else bool(v) for v in values]
        return out
    if all(isinstance(v, (int, float, np.integer, np.floating)) and not _is_bool(v) for v in present):
        return np.array([math.nan if v is None else float(v) for v in values], dtype=float)
    out = np.empty(len(values), dtype=object)
    out[:] = [v if (v is None or isinstance(v, str)) else str(v) for v in values]
    return out


class ResultsTable:
    """A tidy table of sweep results: ``table["eta"]`` is a numpy column; ``len(table)`` rows.

    Parameters
    ----------
    columns : dict of str to ndarray, optional
        The named columns (float64 for numbers with NaN for missing, bool, or object).

    Raises
    ------
    ValueError
        If the columns are of unequal lengths.
    """

    def __init__(self, columns: dict[str, np.ndarray] | None = None):
        self.columns = dict(columns or {})
        lengths = {len(v) for v in self.columns.values()}
        if len(lengths) > 1:
            raise ValueError(f"ResultsTable: columns of unequal lengths {sorted(lengths)}")

    @classmethod
    def from_rows(cls, rows: list[dict]) -> "ResultsTable":
        """A table from row dicts: the union of their columns (``key``, ``status``, ``error`` first).

        Parameters
        ----------
        rows : list of dict
            The rows (a missing cell is None).

        Returns
        -------
        ResultsTable
            The table.
        """
        names = _union_names(rows)
        return cls({n: _column([r.get(n) for r in rows]) for n in names})

    def __len__(self) -> int:
        """The number of rows."""
        return len(next(iter(self.columns.values()))) if self.columns else 0

    def __contains__(self, name) -> bool:
        """Whether the table has a column ``name``."""
        return name in self.columns

    def __getitem__(self, name: str) -> np.ndarray:
        """The column ``name``.

        Raises
        ------
        KeyError
            If there is no such column (the message lists the columns).
        """
        try:
            return self.columns[name]
        except KeyError:
            raise KeyError(f"results table: no column {name!r}; columns: {sorted(self.columns)}") from None

    def names(self) -> list[str]:
        """The column names, in order."""
        return list(self.columns)

    def rows(self) -> list[dict]:
        """The rows as dicts of Python values (NaN read back as None)."""
        names = self.names()
        return [{n: _py(self.columns[n][i]) for n in names} for i in range(len(self))]

    def mask(self, **equal) -> np.ndarray:
        """Rows where every ``column == value``.

        ``None`` matches a missing value; floats compare within 1e-9 relative; a ``__`` in a name stands for
        the dot of ``section.name`` columns. A column the table lacks matches only ``None``.

        Parameters
        ----------
        **equal
            ``column=value`` filters.

        Returns
        -------
        ndarray of bool
            The selection.
        """
        m = np.ones(len(self), dtype=bool)
        for name, value in equal.items():
            col = self.columns.get(name.replace("__", "."))
            if col is None:
                m &= value is None
                continue
            m &= _equal(col, value)
        return m

    def where(self, mask=None, **equal) -> "ResultsTable":
        """The rows selected by a boolean ``mask`` and/or ``column=value`` filters.

        In keyword filters a ``__`` in the name stands for the dot of ``section.name`` columns.

        Parameters
        ----------
        mask : array_like of bool, optional
            A row selection.
        **equal
            ``column=value`` filters, as for :meth:`mask`.

        Returns
        -------
        ResultsTable
            The selected rows.
        """
        m = self.mask(**equal)
        if mask is not None:
            m &= np.asarray(mask, dtype=bool)
        return ResultsTable({n: c[m] for n, c in self.columns.items()})

    def unique(self, name: str) -> list:
        """The distinct values of a column, sorted; None (missing) last.

        Parameters
        ----------
        name : str
            The column.

        Returns
        -------
        list
            The values.
        """
        col = self[name]
        if col.dtype == float:
            vals = sorted({float(v) for v in col if not math.isnan(v)})
            return vals + ([None] if np.isnan(col).any() else [])
        return sorted({_py(v) for v in col}, key=lambda v: (v is None, str(v)))

    def sort(self, *names: str) -> "ResultsTable":
        """The rows sorted by the columns ``names`` (the first the primary key).

        Returns
        -------
        ResultsTable
            The sorted table.
        """
        order = np.lexsort([self[n] for n in reversed(names)])
        return ResultsTable({n: c[order] for n, c in self.columns.items()})

    def write(self, path: str | Path) -> Path:
        """Write the whole table (``.csv`` or ``.parquet``).

        Parameters
        ----------
        path : str or Path
            The file (its folder is made); written to a temporary file and then replaced.

        Returns
        -------
        Path
            ``path``.

        Raises
        ------
        ValueError
            If the suffix is neither ``.csv`` nor ``.parquet``.
        """
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        if _kind(path) == "csv":
            _write_csv(path, self.names(), self.rows())
        else:
            _write_parquet(path, self)
        return path


def _py(v):
    """A cell as a Python value: numpy bools as bool, floats as float with NaN as None."""
    if isinstance(v, np.bool_):
        return bool(v)
    if isinstance(v, (float, np.floating)):
        return None if math.isnan(v) else float(v)
    return v


def _equal(col: np.ndarray, value) -> np.ndarray:
    """Where ``col == value``: None matches missing values, floats within 1e-9 relative."""
    if value is None:
        if col.dtype == float:
            return np.isnan(col)
        return np.array([v is None for v in col], dtype=bool)
    if col.dtype == float and isinstance(value, (int, float)) and not isinstance(value, bool):
        return np.abs(col - value) <= 1e-9 * max(abs(value), 1.0)
    return np.array([v == value for v in col], dtype=bool)


def _union_names(rows: list[dict]) -> list[str]:
    """The columns of ``rows`` in order of appearance, ``key``, ``status``, ``error`` first."""
    names = list(FIRST_COLUMNS)
    seen = set(names)
    for r in rows:
        for n in r:
            if n not in seen:
                seen.add(n)
                names.append(n)
    return names


def _cell(v) -> str:
    """A value's CSV text: empty for None and NaN, ``repr`` of floats (so that they read back exactly)."""
    if v is None:
        return ""
    if isinstance(v, (bool, np.bool_)):
        return str(bool(v))
    if isinstance(v, (float, np.floating)):
        return "" if math.isnan(v) else repr(float(v))
    if isinstance(v, np.integer):
        return str(int(v))
    return str(v)


def _write_csv(path: Path, names: list[str], rows: list[dict]) -> None:
    """Write a CSV table atomically (a temporary file, then replaced)."""
    tmp = path.with_name(path.name + ".tmp")
    with tmp.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(names)
        for r in rows:
            w.writerow([_cell(r.get(n)) for n in names])
    os.replace(tmp, path)


def _float_or_none(text: str):
    """The text as a float, or None if it is not a number."""
    try:
        return float(text)
    except ValueError:
        return None


def _read_csv_rows(path: Path) -> list[dict]:
    """Rows of a CSV table, typed by column.

    All True/False → bool, all numbers → float, else text (so that a text column of digits, e.g. foil
    "0012", stays text); an empty cell is missing. A row cut short (by a kill) is dropped.
    """
    with path.open(newline="") as fh:
        reader = csv.reader(fh)
        try:
            names = next(reader)
        except StopIteration:
            return []
        raw = [cells for cells in reader if len(cells) == len(names)]  # a row cut short by a kill: dropped
    converters = []
    for j in range(len(names)):
        cells = [r[j] for r in raw if r[j] != ""]
        if cells and all(c in ("True", "False") for c in cells):
            converters.append(lambda c: c == "True")
        elif all(_float_or_none(c) is not None for c in cells):
            converters.append(float)
        else:
            converters.append(str)
    return [{n: (None if c == "" else conv(c)) for n, c, conv in zip(names, r, converters)} for r in raw]


def _write_parquet(path: Path, table: ResultsTable) -> None:
    """Write a Parquet table atomically (object columns as booleans or text)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    arrays = {}
    for n, c in table.columns.items():
        if c.dtype != object:
            arrays[n] = pa.array(c)
        elif all(v is None or _is_bool(v) for v in c):
            arrays[n] = pa.array([None if v is None else bool(v) for v in c], type=pa.bool_())
        else:
            arrays[n] = pa.array([None if v is None else str(v) for v in c], type=pa.string())
    tmp = path.with_name(path.name + ".tmp")
    pq.write_table(pa.table(arrays), tmp)
    os.replace(tmp, path)


def _read_parquet_rows(path: Path) -> list[dict]:
    """The rows of a Parquet table."""
    import pyarrow.parquet as pq

    return pq.read_table(path).to_pylist()


def _read_rows(path: Path) -> list[dict]:
    """The rows of a table, plus those of its journal for a Parquet table."""
    rows = []
    if path.exists():
        rows = _read_csv_rows(path) if _kind(path) == "csv" else _read_parquet_rows(path)
    if _kind(path) == "parquet" and journal_path(path).exists():
        rows += _read_csv_rows(journal_path(path))
    return rows


def read_results(path: str | Path) -> ResultsTable:
    """Read a results table (``.csv`` or ``.parquet``, plus an unfinished sweep's journal).

    A later row of a key (a rerun) replaces an earlier one.

    Parameters
    ----------
    path : str or Path
        The table.

    Returns
    -------
    ResultsTable
        The table, one row per key.

    Raises
    ------
    FileNotFoundError
        If neither the table nor (for Parquet) its journal exists.
    ValueError
        If the suffix is unknown, or the table is Parquet and pyarrow is not installed.
    """
    path = Path(path)
    if not path.exists() and not (path.suffix.lower() in (".parquet", ".pq") and journal_path(path).exists()):
        raise FileNotFoundError(f"results table {str(path)!r}: no such file")
    if _kind(path) == "parquet" and not parquet_available():
        raise ValueError(f"results table {str(path)!r}: reading Parquet needs pyarrow (pip install pyarrow)")
    return ResultsTable.from_rows(_latest(_read_rows(path)))


def _latest(rows: list[dict]) -> list[dict]:
    """One row per key: a later row (a rerun) replaces an earlier one."""
    by_key = {}
    for r in rows:
        by_key[r.get("key")] = r
    return list(by_key.values())


class ResultsWriter:
    """Appends finished runs to a results table; see the module docstring.

    ``done_keys`` are the keys already in the table with ``status == "ok"`` (failed runs are retried on
    the next resume). Use as a context manager, or call :meth:`close`. An existing CSV table is
    normalised to one row per key on opening.

    Parameters
    ----------
    path : str or Path
        The table (``.csv`` or ``.parquet``; its folder is made).

    Raises
    ------
    ValueError
        If the suffix is unknown, or the table is Parquet and pyarrow is not installed.
    """

    def __init__(self, path: str | Path):
        self.path = Path(path)
        self.kind = _kind(self.path)
        if self.kind == "parquet" and not parquet_available():
            raise ValueError(f"results table {str(self.path)!r}: writing Parquet needs pyarrow; give a .csv path")
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._rows = _latest(_read_rows(self.path))
        self.done_keys = {r["key"] for r in self._rows if r.get("status") == "ok"}
        self._journal = self.path if self.kind == "csv" else journal_path(self.path)
        self._names = _union_names(self._rows)
        if self.kind == "csv" and self._rows:
            _write_csv(self.path, self._names, self._rows)  # normalised: one row per key
        self._fh = None

    def _open(self, names: list[str]) -> None:
        """(Re)open the journal for appending with header ``names``, rewriting it if the columns grew."""
        if self._fh is not None:
            self._fh.close()
        existing = _read_csv_rows(self._journal) if self._journal.exists() else []
        _write_csv(self._journal, names, existing)
        self._fh = self._journal.open("a", newline="")
        self._writer = csv.writer(self._fh)
        self._names = names

    def add(self, row: dict) -> None:
        """Record one finished run (flushed to disk at once).

        Parameters
        ----------
        row : dict
            The run's row; it replaces an earlier row of its key.
        """
        self._rows = [r for r in self._rows if r.get("key") != row.get("key")] + [row]
        if row.get("status") == "ok":
            self.done_keys.add(row["key"])
        new = [n for n in row if n not in self._names]
        if self._fh is None or new:
            self._open(self._names + new)
        self._writer.writerow([_cell(row.get(n)) for n in self._names])
        self._fh.flush()

    def table(self) -> ResultsTable:
        """The table of every row so far."""
        return ResultsTable.from_rows(self._rows)

    def close(self) -> None:
        """Close the journal and write the table whole (a Parquet table's journal is then removed)."""
        if self._fh is not None:
            self._fh.close()
            self._fh = None
        if self.kind == "csv":
            if self._rows:
                _write_csv(self.path, _union_names(self._rows), self._rows)
        elif self._rows:
            _write_parquet(self.path, self.table())
            if journal_path(self.path).exists():
                journal_path(self.path).unlink()

    def __enter__(self):
        """Return the writer."""
        return self

    def __exit__(self, *exc):
        """Close the writer; exceptions propagate."""
        self.close()
        return False
