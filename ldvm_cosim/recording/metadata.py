"""What a recording says about itself: topic names, MCAP metadata records, deterministic strings.

Metadata records (MCAP ``Metadata``, string → string maps), written at the start of the file:

* ``ldvm_cosim`` — ``software`` ("ldvm-cosim"), ``version`` (``ldvm_cosim.__version__``),
  ``schema`` (the protobuf package), ``step_topic``, ``wake_topic``, ``snapshot_every``,
  ``time_unit`` and ``log_time`` (how log times relate to simulation time).
* ``config`` — ``json``: the whole ``SolverConfig.as_dict()`` as JSON (keys sorted; floats written with
  ``repr`` so they read back bit for bit); and, for people browsing the file, one key per setting
  (nested ones dotted, e.g. ``scheme.name``) whose value is that setting in JSON.
* ``run`` — only if the caller gave ``metadata=``: their keys and values, as strings.

No wall-clock time, host name or path appears anywhere, so the same run gives the same bytes.
"""

from __future__ import annotations

import json

__all__ = [
    "STEP_TOPIC",
    "WAKE_TOPIC",
    "SOFTWARE_RECORD",
    "CONFIG_RECORD",
    "RUN_RECORD",
    "software_metadata",
    "config_metadata",
    "run_metadata",
    "config_from_metadata",
    "time_to_ns",
]

STEP_TOPIC = "/step"
WAKE_TOPIC = "/wake"
SOFTWARE_RECORD = "ldvm_cosim"
CONFIG_RECORD = "config"
RUN_RECORD = "run"


def time_to_ns(t: float) -> int:
    """MCAP log time of simulation time ``t``: ``round(t * 1e9)`` (t in the config's time unit)."""
    return int(round(float(t) * 1e9))


def software_metadata(version: str, schema_package: str, snapshot_every: int | None) -> dict[str, str]:
    """The ``ldvm_cosim`` metadata record (see the module docstring).

    Parameters
    ----------
    version : str
        The ldvm-cosim version.
    schema_package : str
        The protobuf package.
    snapshot_every : int or None
        Steps between wake snapshots (None: 0).

    Returns
    -------
    dict of str
        The record.
    """
    return {
        "software": "ldvm-cosim",
        "version": str(version),
        "schema": schema_package,
        "step_topic": STEP_TOPIC,
        "wake_topic": WAKE_TOPIC,
        "snapshot_every": str(int(snapshot_every or 0)),
        "time_unit": "time unit of the SolverConfig (c/U when non-dimensional)",
        "log_time": "round(simulation time * 1e9) ns; publish_time = log_time",
    }


def _flatten(prefix: str, value, out: dict[str, str]) -> None:
    """One key per setting of ``value`` (nested ones dotted) into ``out``, each value as JSON."""
    if isinstance(value, dict):
        for key in sorted(value):
            _flatten(f"{prefix}.{key}" if prefix else str(key), value[key], out)
    else:
        out[prefix] = json.dumps(value)


def config_metadata(config) -> dict[str, str]:
    """The ``config`` metadata record of a ``SolverConfig``.

    Parameters
    ----------
    config : SolverConfig
        The run's configuration.

    Returns
    -------
    dict of str
        ``json`` (the whole configuration, keys sorted) and one key per setting.
    """
    d = config.as_dict()
    out = {"json": json.dumps(d, sort_keys=True, separators=(",", ":"))}
    _flatten("", d, out)
    return out


def run_metadata(extra: dict | None) -> dict[str, str] | None:
    """The ``run`` metadata record of the caller's ``metadata=``, or None without it.

    Keys as strings, in sorted order; a value that is not a string is written as JSON.
    """
    if not extra:
        return None
    return {str(k): v if isinstance(v, str) else json.dumps(v) for k, v in sorted(extra.items())}


def config_from_metadata(record: dict[str, str]):
    """Rebuild the ``SolverConfig`` from a ``config`` metadata record.

    Parameters
    ----------
    record : dict of str
        The record (its ``json`` key is read).

    Returns
    -------
    SolverConfig
        The run's configuration.
    """
    from ..aero.config import SolverConfig

    return SolverConfig.from_dict(json.loads(record["json"]))
