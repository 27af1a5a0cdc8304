"""Start-up: ``ldvm-cosim run`` on a tiny case with numba's cache cold, then warm."""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path

from ..markdown import Bullets

NAME = "cold_start"
LABEL = "cold start"
TITLE = "Start-up"

_CASE = textwrap.dedent("""
    [solver]
    dt = 0.015
    [motion]
    kind = "harmonic"
    k = 0.5
    alpha_amp_deg = 1.0
    [run]
    n_steps = 20
""")


def cold_start(tmp: Path) -> dict:
    """Wall time [s] of the command with an empty numba cache in ``tmp`` (``cold``), then again (``warm``)."""
    case = tmp / "tiny.toml"
    case.write_text(_CASE)
    exe = [sys.executable, "-m", "ldvm_cosim.cli", "run", str(case), "--json"]
    out = {}
    cache = tmp / "numba-cache"
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache))
    for label in ("cold", "warm"):
        t0 = time.perf_counter()
        subprocess.run(exe, env=env, check=True, capture_output=True)
        out[label] = time.perf_counter() - t0
    return out


def measure(quick: bool, results: dict) -> dict:
    """The two start-up times (``cold_start``)."""
    with tempfile.TemporaryDirectory() as d:
        return {"cold_start": cold_start(Path(d))}


def describe(results: dict) -> list | None:
    """One line; None when never measured."""
    if "cold_start" not in results:
        return None
    c = results["cold_start"]
    return [Bullets([f"`ldvm-cosim run` on a 20-step case: numba cache cold {c['cold']:.2f} s, "
                     f"warm **{c['warm']:.2f} s** (target ≤ 5 s)"])]
