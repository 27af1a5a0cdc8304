"""The coupled gust response of the typical section against a linear reference written apart from the
LDVM (ldvm_cosim.theory.gust_section), the peak-load envelope and its command line.

The section is the NACA-685-type wing without its flap (examples/flutter_sections.py) at U* = 1.2,
78 % of its linear flutter speed (1.545), in 1 − cos gusts of w/U = 0.01, LEVs off. The LDVM's
error in the peaks is first order in dt (the loads' phase lag, ~k dt): at H = 2.5 chords the pitch
peak is 2.4 % low at dt = 0.03, 1.3 % at 0.015 and 0.7 % at 0.0075 (docs/validation/gust_response.md).
"""

import json
import math

import numpy as np
import pytest

from ldvm_cosim.atmosphere.envelope import envelope_table, gust_envelope, parse_lengths
from ldvm_cosim.atmosphere.profiles import OneMinusCosine, SharpEdged
from ldvm_cosim.atmosphere.response import gust_response
from ldvm_cosim.structure.parameters import SectionParameters
from ldvm_cosim.theory.gust_section import (KUSSNER_LE_FIT, WAGNER_FIT, frequency_response, prescribed_motion_loads,
                                            state_space_response)
from ldvm_cosim.theory.theodorsen import aero_matrix, harmonic_loads, theodorsen_operators
from ldvm_cosim.theory.wagner import WAGNER_JONES, exponential_indicial, exponential_lift_deficiency, kussner, wagner

# NACA Report 685-type wing without its flap (examples/flutter_sections.py: NACA685_2DOF)
SECTION = SectionParameters(mu=4.0, a=-0.4, x_alpha=0.2, r_alpha2=0.25, omega_h=0.25)
SPEED = 1.2
KEYS = ("h_over_b_peak", "alpha_deg_peak", "cl_peak")


def relative(got: dict, want: dict, key: str) -> float:
    return got[key]["value"] / want[key]["value"] - 1.0


# ------------------------------------------------------------------ the linear reference alone


def test_the_exponential_fits_follow_the_exact_indicial_functions():
    s = np.array([0.5, 1.0, 2.0, 4.0, 8.0, 15.0, 30.0, 60.0, 120.0])
    psi = kussner(s)
    fit = exponential_indicial(s, KUSSNER_LE_FIT)
    assert float(exponential_indicial(0.0, KUSSNER_LE_FIT)) == pytest.approx(0.0, abs=1e-4)   # LE-referred: ψ(0) = 0
    assert np.max(np.abs(fit - psi)) < 0.01
    assert np.max(np.abs(fit - psi)[s >= 2]) < 0.006
    # Sears' two-lag approximation does worse in the tail: the fit is not just a restatement of it
    assert np.max(np.abs(kussner(s, "sears") - psi)) > 0.03
    phi = wagner(s)
    assert float(exponential_indicial(0.0, WAGNER_FIT)) == pytest.approx(0.5, abs=1e-4)
    assert np.max(np.abs(exponential_indicial(s, WAGNER_FIT) - phi)) < 0.0015


def test_the_aerodynamics_alone_on_a_fixed_plate_in_a_sharp_gust_is_kussner():
    """Cl/(2π w/U) = ψ(s) within 0.01, and the gust lift acts at the quarter chord (no moment there)."""
    s = np.arange(0.0, 40.0, 0.01)
    w = np.full_like(s, 0.02)
    cl, cm_quarter = prescribed_motion_loads(s, 0 * s, 0 * s, w=w, a=-0.5)
    idx = [int(round(v / 0.01)) for v in (2.0, 5.0, 10.0, 20.0, 35.0)]
    got = cl[idx] / (2 * math.pi * 0.02)
    np.testing.assert_allclose(got, kussner(s[idx]), atol=0.01)
    assert np.max(np.abs(cm_quarter)) < 1e-12
    _, cm_pivot = prescribed_motion_loads(s, 0 * s, 0 * s, w=w, a=-0.4)       # pivot aft of c/4: nose-up
    np.testing.assert_allclose(cm_pivot[idx], cl[idx] * 0.05, rtol=1e-12)


def _first_harmonic(s, y, k, periods):
    """The complex amplitude of e^{iks} in y over the last ``periods`` whole periods."""
    span = periods * 2 * math.pi / k
    m = s > s[-1] - span
    return 2.0 * np.mean(y[m] * np.exp(-1j * k * s[m]))


@pytest.mark.parametrize("k", [0.1, 0.5, 1.0])
def test_the_aerodynamics_alone_in_harmonic_motion_is_theodorsen(k):
    """Pitch and plunge about x/c = 0.3 from rest: after the transient, Cl and Cm are Theodorsen's with
    the lag's own C(k) (integration and operators right) and within 0.5 % of the exact C(k) with the
    four-term Wagner fit; Jones' lift deficiency is up to 2.3 % off C(k)."""
    ds = 0.005
    periods = 3
    s = np.arange(0.0, 150.0 + periods * 2 * math.pi / k, ds)
    pitch, plunge = 0.01 * np.sin(k * s), 0.02 * np.sin(k * s)
    ops = theodorsen_operators(-0.4)
    for terms, bound in ((WAGNER_JONES, None), (WAGNER_FIT, 0.005)):
        for alpha, h in ((pitch, 0 * s), (0 * s, plunge)):
            cl, cm = prescribed_motion_loads(s, alpha, h, a=-0.4, wagner_terms=terms)
            got = np.array([_first_harmonic(s, cl, k, periods), _first_harmonic(s, cm, k, periods)])
            q = np.array([-2.0 * -1j * 0.01 if h is plunge else 0.0, -0.01j if alpha is pitch else 0.0])
            force = aero_matrix(k, ops, exponential_lift_deficiency(k, terms))[0] @ q
            same_lag = np.array([-force[0], 0.5 * force[1]])
            np.testing.assert_allclose(got, same_lag, rtol=5e-4)
            if bound is not None:
                exact = harmonic_loads(k, alpha0=0.01 if alpha is pitch else 0.0, h0=0.01 if h is plunge else 0.0,
                                       phase_alpha=-math.pi / 2, phase_h=-math.pi / 2, pivot=0.3)
                assert abs(got[0] / exact.cl - 1) < bound


@pytest.mark.parametrize("length", [2.5, 10.0])
def test_the_state_space_and_the_exact_frequency_response_agree(length):
    gust = OneMinusCosine(0.01, length)
    duration = gust.duration + 30.0
    exact = frequency_response(SECTION, SPEED, gust, duration, dt=0.01, padding=2500.0)
    fitted = state_space_response(SECTION, SPEED, gust, duration, dt=0.01, wagner_terms=WAGNER_FIT)
    jones = state_space_response(SECTION, SPEED, gust, duration, dt=0.01)
    pe, pf, pj = exact.peaks(), fitted.peaks(), jones.peaks()
    for key in KEYS:
        assert abs(relative(pf, pe, key)) < 0.006, key
        assert abs(relative(pj, pe, key)) < 0.02, key
    assert np.max(np.abs(fitted.h_over_b - exact.h_over_b)) < 0.01 * np.max(np.abs(exact.h_over_b))
    assert pe["h_over_b_peak"]["value"] > 0          # an up-gust lifts the section


def test_the_linear_reference_is_linear_and_refuses_a_flap_or_a_bad_speed():
    small = state_space_response(SECTION, SPEED, OneMinusCosine(0.001, 5.0), 20.0)
    large = state_space_response(SECTION, SPEED, OneMinusCosine(0.01, 5.0), 20.0)
    np.testing.assert_allclose(large.alpha, 10 * small.alpha, rtol=1e-9, atol=1e-15)
    flap = SectionParameters(mu=4.0, a=-0.4, x_alpha=0.2, r_alpha2=0.25, omega_h=0.25, c=0.6, r_beta2=0.0012,
                             omega_beta=0.3)
    with pytest.raises(ValueError, match="flap"):
        frequency_response(flap, SPEED, SharpEdged(0.01), 10.0)
    with pytest.raises(ValueError, match="speed_index"):
        state_space_response(SECTION, -1.0, SharpEdged(0.01), 10.0)


# ------------------------------------------------------------------ the coupled LDVM


@pytest.fixture(scope="module")
def short_gust_reference():
    gust = OneMinusCosine(0.01, 2.5)
    return gust, frequency_response(SECTION, SPEED, gust, 12.0, dt=0.005).peaks()


@pytest.mark.parametrize("master", ["explicit", "implicit"])
def test_the_coupled_ldvm_peaks_are_within_3_percent_of_the_linear_reference(master, short_gust_reference):
    """H = 2.5 chords, dt = 0.015: measured +0.06 % (h/b), −1.3 % (α), −0.9 % (Cl)."""
    gust, want = short_gust_reference
    got, hist = gust_response(SECTION, SPEED, gust, dt=0.015, duration=12.0, master=master)
    assert got["master"] == master and got["path"] == "python"
    for key in ("h_over_b_peak", "alpha_deg_peak"):
        assert abs(relative(got, want, key)) < 0.03, (key, got[key], want[key])
        assert got[key]["t"] == pytest.approx(want[key]["t"], abs=0.1)
    assert abs(relative(got, want, "cl_peak")) < 0.03
    if master == "implicit":
        assert got["unconverged_steps"] == 0 and got["mean_iterations"] > 1


def test_gust_response_refuses_bad_arguments_naming_them():
    with pytest.raises(ValueError, match="master"):
        gust_response(SECTION, SPEED, SharpEdged(0.01), master="jacobi")
    with pytest.raises(ValueError, match="dt"):
        gust_response(SECTION, SPEED, SharpEdged(0.01), dt=0.0)
    with pytest.raises(ValueError, match="lesp_crit"):
        gust_response(SECTION, SPEED, SharpEdged(0.01), lesp_crit=0.1, fmus=("a.fmu", "b.fmu"))


# ------------------------------------------------------------------ the envelope and the command line


def test_parse_lengths_names_the_bad_entry():
    assert parse_lengths("2.5, 5,10") == [2.5, 5.0, 10.0]
    assert parse_lengths([1, 2.5]) == [1.0, 2.5]
    for bad, word in (("", "none"), ("2.5,x", "'x'"), ("5,-1", "'-1'"), ("nan", "nan"), ([True], "True")):
        with pytest.raises(ValueError, match=word):
            parse_lengths(bad)


def test_the_envelope_rows_compare_ldvm_and_linear_peaks():
    result = gust_envelope(SECTION, SPEED, [1.0], amplitude=0.005, settle=3.0, dt=0.03, reference="state-space")
    (row,) = result["rows"]
    assert row["length"] == 1.0 and row["duration"] == pytest.approx(5.0, abs=0.03)
    for key in ("h_over_b", "alpha_deg", "cl"):
        assert row[key]["ldvm"] > 0 and row[key]["linear"] > 0
        assert row[key]["error"] == pytest.approx(row[key]["ldvm"] / row[key]["linear"] - 1)
        assert abs(row[key]["error"]) < 0.1
    assert "H [c]" in envelope_table(result)
    with pytest.raises(ValueError, match="amplitude"):
        gust_envelope(SECTION, SPEED, [1.0], amplitude=0.0)
    with pytest.raises(ValueError, match="reference"):
        gust_envelope(SECTION, SPEED, [1.0], reference="sears")


CASE = """
[section]
mu = 4.0
a = -0.4
x_alpha = 0.2
r_alpha2 = 0.25
omega_h = 0.25

[gust]
kind = "one_minus_cosine"
amplitude = 0.005
length = 5.0

[run]
speed_index = 1.2
duration = 4.0
dt = 0.03
"""


def test_the_gust_command_runs_the_envelope_with_json_and_a_table(tmp_path, capsys):
    from ldvm_cosim.cli import main

    case = tmp_path / "section.toml"
    case.write_text(CASE)
    png = tmp_path / "env.png"
    assert main(["gust", str(case), "--envelope", "1,1.5", "--settle", "2", "--json", "--plot", str(png),
                 "--reference", "state-space"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert [r["length"] for r in out["rows"]] == [1.0, 1.5] and out["master"] == "explicit"
    assert out["reference"] == "state-space"
    assert out["amplitude"] == 0.005 and png.is_file() and png.stat().st_size > 1000
    assert main(["gust", str(case), "--envelope", "1", "--settle", "2", "--master", "implicit",
                 "--reference", "state-space"]) == 0
    text = capsys.readouterr().out
    assert "implicit master" in text and "|alpha| [deg] LDVM" in text


@pytest.mark.parametrize("extra, change, word", [
    (["--envelope", "1,zero"], None, "'zero'"),
    (["--envelope", "1"], ('kind = "one_minus_cosine"\namplitude = 0.005\nlength = 5.0',
                           'kind = "sharp"\namplitude = 0.005'), "one_minus_cosine"),
    (["--envelope", "1"], ("dt = 0.03", "dt = 0.03\nlesp_crit = 0.1"), "lesp_crit"),
    (["--envelope", "1", "--settle", "-1"], None, "settle"),
    (["--envelope", "1", "--out", "x.csv"], None, "--out"),
    (["--plot", "x.png"], None, "--envelope"),
    ([], ("dt = 0.03", 'dt = 0.03\nmaster = "gauss"'), "master"),
])
def test_the_gust_command_refuses_bad_input_naming_it(tmp_path, capsys, extra, change, word):
    from ldvm_cosim.cli import main

    case = tmp_path / "section.toml"
    case.write_text(CASE if change is None else CASE.replace(*change))
    assert main(["gust", str(case), *extra]) == 2
    assert word in capsys.readouterr().err


# ------------------------------------------------------------------ validation: H sweep and the FMUs

SWEEP = (2.5, 5.0, 10.0, 25.0)


@pytest.mark.validation
@pytest.mark.parametrize("master", ["explicit", "implicit"])
def test_the_peak_envelope_over_h_is_within_3_percent(master):
    result = gust_envelope(SECTION, SPEED, SWEEP, amplitude=0.01, settle=30.0, dt=0.015, master=master)
    for row in result["rows"]:
        for key in ("h_over_b", "alpha_deg"):
            assert abs(row[key]["error"]) < 0.03, (row["length"], key, row[key])


@pytest.fixture(scope="module")
def fmus(fmu_folder):
    from ldvm_cosim.fmu.testing import built_fmu

    folder = fmu_folder
    return built_fmu(folder, model="aero"), built_fmu(folder, model="section")


@pytest.mark.validation
@pytest.mark.parametrize("master", ["explicit", "implicit"])
def test_the_two_fmus_in_a_gust_give_the_python_response(master, fmus):
    """Explicit: bit for bit the Python pair; implicit (section FMU without hold_loads): to the coupling
    tolerance; both within 3 % of the linear reference."""
    gust = OneMinusCosine(0.01, 5.0)
    duration = gust.duration + 30.0
    want = frequency_response(SECTION, SPEED, gust, duration).peaks()
    got, hist = gust_response(SECTION, SPEED, gust, duration=duration, master=master, fmus=fmus)
    python, phist = gust_response(SECTION, SPEED, gust, duration=duration, master=master)
    assert got["path"] == "fmu"
    if master == "explicit":
        np.testing.assert_array_equal(hist["alpha"], phist["alpha"])
        np.testing.assert_array_equal(hist["cl"], phist["cl"])
    else:
        assert float(np.max(np.abs(hist["alpha"] - phist["alpha"]))) < 1e-6
    for key in ("h_over_b_peak", "alpha_deg_peak"):
        assert abs(relative(got, want, key)) < 0.03, (key, got[key], want[key])
