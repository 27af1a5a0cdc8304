"""The coupling masters on a model problem with a known answer: a section in heave with an
aerofoil that is pure apparent mass, lift = −m_a ḧ (ḧ by a backward difference of the rates).

The coupled continuous system is (m + m_a) ḧ + k h = 0, ω = √(k/(m + m_a)). The explicit staggered
scheme is unstable when m_a/m is large (the added-mass instability of partitioned coupling); the
implicit master converges to the monolithic solution.
"""

import math
import pickle

import numpy as np
import pytest

from ldvm_cosim import BodyState
from ldvm_cosim.coupling import (AitkenRelaxation, ConstantRelaxation, CouplingDiverged, ExplicitStaggered,
                                 ImplicitIterative)
from ldvm_cosim.structure import SectionParameters, TypicalSection

# uncoupled heave (x_α = 0); mass m = μπρb² with ρ = 1, b = 1/2
MU = 4.0
PARAMS = SectionParameters(mu=MU, a=0.0, x_alpha=0.0, r_alpha2=0.25, omega_h=0.5)
MASS = MU * math.pi * 0.25


class ApparentMassAero:
    """lift = −m_a (ḣ_{n+1} − ḣ_n)/dt; moment 0. Explicit state (ḣ_n, t, committed steps)."""

    def __init__(self, added_mass):
        self.added_mass = added_mass
        self.h_dot, self.time, self.steps = 0.0, 0.0, 0

    def reset(self, body):
        self.h_dot, self.time, self.steps = body.h_dot, 0.0, 0

    def step(self, body, dt):
        lift = -self.added_mass * (body.h_dot - self.h_dot) / dt
        self.h_dot, self.time, self.steps = body.h_dot, self.time + dt, self.steps + 1
        return _Loads(lift=lift, moment=0.0, hinge_moment=0.0, cl=lift / 0.5)

    def get_state(self):
        return pickle.dumps((self.h_dot, self.time, self.steps))

    def set_state(self, blob):
        self.h_dot, self.time, self.steps = pickle.loads(blob)


class _Loads:
    def __init__(self, **kw):
        self.__dict__.update(kw)


def coupled(master_cls, ratio, dt, n, **kw):
    section = TypicalSection(PARAMS, 2.0)
    aero = ApparentMassAero(ratio * MASS)
    m = master_cls(aero, section, initial=BodyState(h=0.01), **kw)
    return m.run(n, dt), section, aero


def measured_frequency(hist):
    t, h = hist["t"], hist["h"]
    up = np.nonzero((h[:-1] < 0) & (h[1:] >= 0))[0]
    tc = t[up] - h[up] * (t[up + 1] - t[up]) / (h[up + 1] - h[up])
    return 2 * math.pi / np.mean(np.diff(tc))


def exact_frequency(section, ratio):
    return math.sqrt(section.stiffness_matrix[0, 0] / (MASS * (1 + ratio)))


def test_implicit_converges_where_explicit_is_unstable():
    ratio, dt = 3.0, 0.05
    with pytest.raises(CouplingDiverged) as info:
        coupled(ExplicitStaggered, ratio, dt, 4000)
    assert info.value.step > 1 and len(info.value.history) == info.value.step - 1
    hist, section, aero = coupled(ImplicitIterative, ratio, dt, 4000)
    assert hist.unconverged_steps == 0
    assert aero.steps == 4000                      # rollbacks leave exactly one committed step per step
    # bounded (the aerofoil's backward difference damps it a little; the explicit run blew up)
    assert 0.5 * 0.01 < np.max(np.abs(hist["h"][-500:])) <= 0.01
    assert measured_frequency(hist) == pytest.approx(exact_frequency(section, ratio), rel=0.01)


def exact_heave(section, ratio, t):
    return 0.01 * np.cos(exact_frequency(section, ratio) * t)


def test_explicit_is_stable_but_inaccurate_for_a_heavy_section_and_both_converge_with_the_step():
    """m_a/m = 0.3: the staggered scheme's coupling error (its distance from the monolithic solution
    at the same step) is first order and far above the implicit master's; both converge to the
    continuous solution as the step shrinks."""
    ratio = 0.3
    coupling_error = {"explicit": [], "implicit": []}
    error = {"explicit": [], "implicit": []}
    for dt in (0.2, 0.1, 0.05):
        n = int(round(60.0 / dt))
        mono, section, _ = coupled(ImplicitIterative, ratio, dt, n, rtol=1e-13, motion_tol=1e-13, atol=0.0)
        for name, cls in (("explicit", ExplicitStaggered), ("implicit", ImplicitIterative)):
            hist, _, _ = coupled(cls, ratio, dt, n)
            coupling_error[name].append(np.max(np.abs(hist["h"] - mono["h"])) / 0.01)
            error[name].append(np.max(np.abs(hist["h"] - exact_heave(section, ratio, hist["t"]))) / 0.01)
    ce, ci = coupling_error["explicit"], coupling_error["implicit"]
    assert ce[1] > 0.05 and ce[0] / ce[1] > 1.8 and ce[1] / ce[2] > 1.8       # first order, 10 % at dt = 0.1
    assert max(ci) < 1e-3 * min(ce)
    for name, e in error.items():
        assert e[0] > e[1] > e[2] and e[1] / e[2] > 1.6, (name, e)


@pytest.mark.filterwarnings("ignore:overflow encountered")
@pytest.mark.parametrize("predictor, stable, unstable", [("last", 0.9, 1.2), ("linear", 0.3, 0.6)])
def test_explicit_stability_limit_in_the_added_mass_ratio(predictor, stable, unstable):
    """The staggered scheme's stability depends on m_a/m, not on the step: measured limits."""
    for dt in (0.1, 0.025):
        hist, _, _ = coupled(ExplicitStaggered, stable, dt, int(200 / dt), predictor=predictor)
        assert np.max(np.abs(hist["h"])) <= 0.01 + 1e-12
        with pytest.raises(CouplingDiverged):
            hist, _, _ = coupled(ExplicitStaggered, unstable, dt, int(200 / dt), predictor=predictor)
            if np.max(np.abs(hist["h"])) > 1.0:        # grew without overflowing yet: unstable too
                raise CouplingDiverged("grew", hist, len(hist))


def test_relaxations_reach_the_same_solution_and_aitken_needs_fewer_iterations():
    ratio, dt, n = 2.0, 0.05, 400
    a, _, _ = coupled(ImplicitIterative, ratio, dt, n, relaxation=AitkenRelaxation(0.5, reuse=False), rtol=1e-10,
                      motion_tol=1e-10)
    c, _, _ = coupled(ImplicitIterative, ratio, dt, n, relaxation=ConstantRelaxation(0.3), rtol=1e-10,
                      motion_tol=1e-10, max_iterations=400)
    assert a.unconverged_steps == 0 and c.unconverged_steps == 0
    assert np.allclose(a["h"], c["h"], rtol=0, atol=1e-10)
    assert a.mean_iterations < 0.5 * c.mean_iterations


def test_plain_fixed_point_diverges_when_strongly_coupled():
    ratio = 3.0
    hist, _, _ = coupled(ImplicitIterative, ratio, 0.05, 5, relaxation="none", max_iterations=20)
    assert hist.unconverged_steps == 5


def test_unconverged_steps_are_reported_or_raised():
    hist, _, _ = coupled(ImplicitIterative, 2.0, 0.05, 20, max_iterations=2, relaxation=0.5)
    assert hist.unconverged_steps > 0 and hist.max_iterations == 2
    assert np.all(hist["iterations"] <= 2)
    with pytest.raises(CouplingDiverged, match="not converged"):
        coupled(ImplicitIterative, 2.0, 0.05, 20, max_iterations=2, relaxation=0.5, on_unconverged="raise")


def test_history_columns_and_initial_state():
    hist, section, _ = coupled(ImplicitIterative, 0.5, 0.1, 30)
    assert len(hist) == 30 and hist.t[0] == pytest.approx(0.1) and hist.t[-1] == pytest.approx(3.0)
    assert hist.initial.h == 0.01
    assert hist.with_initial("h")[0] == 0.01 and hist.with_initial("t")[0] == 0.0
    assert np.all(np.isnan(hist["cm"]))            # this aerofoil gives no Cm: NaN, not 0
    assert hist["h"][-1] == section.displacement[0]
    assert set(("iterations", "residual", "converged", "lift", "alpha")) <= set(hist.names())


def test_bad_options_are_refused():
    section = TypicalSection(PARAMS, 2.0)

    class NoState:
        def step(self, body, dt):
            return _Loads(lift=0.0, moment=0.0)

    with pytest.raises(ValueError, match="get_state"):
        ImplicitIterative(NoState(), section)
    with pytest.raises(ValueError, match="relaxation"):
        ImplicitIterative(ApparentMassAero(1.0), section, relaxation="magic")
    with pytest.raises(ValueError, match="predictor"):
        ExplicitStaggered(ApparentMassAero(1.0), section, predictor="cubic")
    with pytest.raises(ValueError, match="dt"):
        ExplicitStaggered(ApparentMassAero(1.0), section).run(10, -1.0)


class RefusingAero(ApparentMassAero):
    """Refuses a heave beyond a limit (like the aerofoil refuses |α| > 80°), state untouched."""

    def step(self, body, dt):
        if abs(body.h) > 0.05:
            raise ValueError(f"BodyState.h = {body.h!r}: beyond the limit")
        return super().step(body, dt)


@pytest.mark.parametrize("cls", [ExplicitStaggered, ImplicitIterative])
def test_a_refused_step_leaves_both_components_at_the_start_of_the_step(cls):
    section = TypicalSection(PARAMS, 2.0)
    aero = RefusingAero(0.5 * MASS)
    master = cls(aero, section, initial=BodyState(h=0.01))
    master.run(5, 0.1)
    section.set_loads(np.array([50.0, 0.0]))   # a large lift now: the motion soon goes beyond the limit
    saved = [(section.get_state(), aero.get_state())]

    def keep(k, body, loads, info):
        saved.append((section.get_state(), aero.get_state()))

    with pytest.raises(CouplingDiverged, match="beyond the limit") as info:
        master.run(50, 0.1, callback=keep)
    assert len(info.value.history) == info.value.step - 1 == len(saved) - 1
    assert section.get_state() == saved[-1][0] and aero.get_state() == saved[-1][1]


class _RecordingAero(ApparentMassAero):
    """Also keeps the body state each step was given."""

    def __init__(self, added_mass):
        super().__init__(added_mass)
        self.seen = []

    def step(self, body, dt):
        self.seen.append(body)
        return super().step(body, dt)


def test_jacobi_scheme_gives_the_aerofoil_the_motion_at_the_start_of_the_step():
    """scheme="jacobi" (a parallel master such as libcosim's): the aerofoil sees the structure's
    motion at t as its end-of-step state; the default serial scheme gives it the motion at t + dt."""
    runs = {}
    for scheme in ("gauss-seidel", "jacobi"):
        aero = _RecordingAero(0.2 * MASS)
        master = ExplicitStaggered(aero, TypicalSection(PARAMS, 2.0), initial=BodyState(h=0.01), scheme=scheme)
        hist = master.run(50, 0.05)
        runs[scheme] = (hist, [b.h for b in aero.seen])
    hist, seen = runs["gauss-seidel"]
    np.testing.assert_array_equal(seen, hist["h"])
    hist, seen = runs["jacobi"]
    np.testing.assert_array_equal(seen, hist.with_initial("h")[:-1])
    assert np.max(np.abs(runs["jacobi"][0]["h"] - runs["gauss-seidel"][0]["h"])) > 1e-6
    with pytest.raises(ValueError, match="scheme"):
        ExplicitStaggered(ApparentMassAero(1.0), TypicalSection(PARAMS, 2.0), scheme="parallel")
