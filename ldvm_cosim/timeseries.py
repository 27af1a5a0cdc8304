"""Column time series: the common shape of every run's histories (prescribed and coupled runs).

``columns[name]`` is a float64 array, one value per step, ``t`` (the end of each step, the
aerofoil's time unit) among them. Access as ``series["cl"]`` or ``series.cl``; ``save`` writes CSV or
NumPy ``.npz`` by the file's suffix.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np

__all__ = ["TimeSeries"]


@dataclass
class TimeSeries:
    """Named float64 columns, one value per step, ``t`` among them (see the module docstring).

    Parameters
    ----------
    columns : dict of ndarray
        ``{name: array}``, all of the same length; ``t`` is the end of each step [the aerofoil's time
        unit].
    """

    columns: dict[str, np.ndarray]

    def __getitem__(self, name):
        """The column ``name``."""
        return self.columns[name]

    def __getattr__(self, name):
        """The column ``name`` as an attribute (``AttributeError`` if there is none)."""
        cols = self.__dict__.get("columns", {})
        if name in cols:
            return cols[name]
        raise AttributeError(name)

    def __len__(self):
        """The number of steps (the length of ``t``)."""
        return len(self.columns["t"])

    def names(self):
        """The column names, in order."""
        return tuple(self.columns)

    def to_csv(self, path: str | Path) -> Path:
        """One column per series, full precision (``repr`` of each float).

        Parameters
        ----------
        path : str or Path
            The CSV file.

        Returns
        -------
        Path
            The file written.
        """
        path = Path(path)
        names = self.names()
        with path.open("w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(names)
            for row in zip(*(self.columns[n] for n in names)):
                w.writerow([repr(float(v)) for v in row])
        return path

    def to_npz(self, path: str | Path) -> Path:
        """The columns as a NumPy ``.npz`` archive, one array per name.

        Parameters
        ----------
        path : str or Path
            The file.

        Returns
        -------
        Path
            The file written.
        """
        path = Path(path)
        np.savez(path, **self.columns)
        return path

    def save(self, path: str | Path) -> Path:
        """Write CSV (``.csv``) or NumPy ``.npz`` by the file's suffix.

        Parameters
        ----------
        path : str or Path
            The file.

        Returns
        -------
        Path
            The file written.

        Raises
        ------
        ValueError
            If the suffix is neither ``.csv`` nor ``.npz``.
        """
        path = Path(path)
        if path.suffix.lower() == ".npz":
            return self.to_npz(path)
        if path.suffix.lower() == ".csv":
            return self.to_csv(path)
        raise ValueError(f"history output {str(path)!r}: the suffix must be .csv or .npz")
