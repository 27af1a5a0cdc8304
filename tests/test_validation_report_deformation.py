"""The validation report's section "Camber modes and flap against linear theory"
(ldvm_cosim.validation.report.deformation_section, runs of ldvm_cosim.validation.deformation): run
here on one mode at k = 2 and one flap case at k = 1 with the equivalences; the report runs the
grids of docs/validation/deformation_theory.md."""

import re

import pytest

from ldvm_cosim.validation import deformation as d
from ldvm_cosim.validation.report import deformation_section


def _cells(md: str, first: str) -> list[list[str]]:
    """The cells of the markdown table rows whose first cell is ``first``."""
    return [[c.strip() for c in line.strip().strip("|").split("|")] for line in md.splitlines()
            if re.match(rf"\| {re.escape(first)} \|", line)]


@pytest.fixture(scope="module")
def reduced(tmp_path_factory):
    out = tmp_path_factory.mktemp("report")
    lines = []
    md = deformation_section(out, lines.append, modes=("free-free beam 1",), mode_ks=(2.0,), cases=("flap 90",),
                             case_ks=(1.0,))
    return out, md, lines


def test_the_section_has_its_tables_and_its_figure(reduced):
    out, md, lines = reduced
    assert md.startswith("## Camber modes and flap against linear theory")
    assert "| mode | k | Cl | Cm (pivot 0.25c) | C_Q |" in md
    assert "| case | k | CT LDVM | CT theory | error % |" in md
    assert "| equivalence | quantity | relative error | target | met |" in md
    assert len(_cells(md, "free-free beam 1")) == 1 and len(_cells(md, "flap 90")) == 2   # CT/CP and its split
    assert "`--quick` runs k = 1 only" in md
    assert len(lines) == 3                                     # a mode, a case, the equivalences
    assert (out / "deformation_theory.png").stat().st_size > 10_000
    assert "![Camber modes and flap against linear theory](deformation_theory.png)" in md


def test_the_measured_errors_are_within_their_targets(reduced):
    _, md, _ = reduced
    (mode,) = _cells(md, "free-free beam 1")
    cl, cm, q_force = (float(v) / 100 for v in mode[2:5])
    assert 0 < cl <= d.CL_TARGET and 0 < cm <= d.CM_TARGET and 0 < q_force <= d.Q_FORCE_TARGET, mode
    means = _cells(md, "flap 90")[0]
    ct_error, cp_error = float(means[4]) / 100, float(means[7]) / 100
    assert ct_error <= d.MEAN_TARGET and cp_error <= d.MEAN_TARGET, means
    equivalences = (_cells(md, "uniform mode = heave") + _cells(md, "flap-shaped mode = flap")
                    + _cells(md, "x² table (41 points) = callable"))
    assert len(equivalences) == 6
    assert all(float(row[2]) <= float(row[3]) and row[4] == "yes" for row in equivalences), equivalences
    assert "within the targets Cl 1.5 %, Cm 3.5 % and C_Q 3.5 %" in md and "within the target 2 %" in md and "**outside**" not in md


def test_quick_runs_k_1_only(tmp_path):
    md = deformation_section(tmp_path, lambda line: None, quick=True, modes=(), cases=(), with_equivalences=False)
    assert "This run: k = 1 for the modes, k = 1 for the thrust and power" in md
    assert (tmp_path / "deformation_theory.png").is_file()
