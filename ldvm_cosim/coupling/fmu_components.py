"""The two FMUs as coupling components: the same masters drive Python objects or FMUs (fmpy).

:class:`AeroFmu` wraps an ``LdvmAero.fmu`` instance and is an
:class:`~ldvm_cosim.coupling.components.AeroComponent`; :class:`SectionFmu` wraps an
``LdvmSection.fmu`` instance and is a :class:`~ldvm_cosim.coupling.components.StructureComponent`.
Both run through ``fmpy.fmi2.FMU2Slave`` (:class:`ldvm_cosim.fmu.drive.SlaveSession`), so
:class:`~ldvm_cosim.coupling.ExplicitStaggered` and :class:`~ldvm_cosim.coupling.ImplicitIterative`
run unchanged over them::

    with AeroFmu("LdvmAero.fmu", {"pivot": 0.3, "n_nodes": 30}) as aero, \\
            SectionFmu("LdvmSection.fmu", {"mu": 4.0, "a": -0.4, ...}) as section:
        hist = ExplicitStaggered(aero, section, initial=BodyState(alpha=0.035)).run(300, 0.05)

What each component call becomes in FMI terms:

* ``step`` — ``fmi2SetReal`` of the inputs, ``fmi2DoStep(t, dt)``, ``fmi2GetReal`` (Integer,
  Boolean) of the outputs. A failed step (fmi2Discard) raises ``ValueError`` with the FMU's
  ``last_error`` (the masters turn it into :class:`~ldvm_cosim.coupling.CouplingDiverged`); the
  FMU itself is unchanged then.
* ``get_state`` / ``set_state`` — ``fmi2GetFMUstate`` + ``fmi2SerializeFMUstate`` (the state as
  bytes, the handle freed at once, so nothing leaks however many snapshots a master drops) and
  ``fmi2DeSerializeFMUstate`` + ``fmi2SetFMUstate``; the snapshot also carries the communication
  time (and, for the section, the force the master last gave it).
* ``reset(body)`` — a new instance initialised at ``body`` (pythonfmu 0.7.0 has no working
  ``fmi2Reset``); skipped when the instance is fresh and already there.

**The section FMU and the masters' load convention.** :class:`~ldvm_cosim.structure.TypicalSection`
has two load calls: ``set_loads(Q)`` (replace the force acting now) and ``step(Q₁, dt)`` (Q₁ the force
at the end of the step). An FMU only has inputs and ``doStep``. With ``hold_loads = true`` (the
FMU's default) the inputs replace the force at t *and* are the force at t + dt; a master's step is
then reproduced exactly when the load it steps with is the force it set (the explicit master with
the "last" predictor, serial or parallel). :class:`SectionFmu` checks that and refuses any other
load with a ``ValueError`` (rather than computing something else silently). With
``hold_loads = false`` the inputs are the end-of-step force only and the force at t is the FMU's
own (the previous step's input): ``set_loads`` cannot reach the FMU, so the start force is the
last iterate the master gave instead of the aerofoil's final answer. For the implicit master the
two differ by the convergence tolerance, so the FMU pair then agrees with the Python pair to that
tolerance, not bitwise (see tests/test_fmu_coupled.py).
"""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np

from ..aero.state import BodyState, Loads
from .history import MOTION_FIELDS

__all__ = ["AeroFmu", "SectionFmu"]


class _FmuComponent:
    """One FMU instance behind a coupling component: extraction, (re)instantiation, state, close.

    Parameters
    ----------
    fmu : str or Path
        The FMU file (not read when ``unzip_dir`` is given).
    parameters : dict or None
        FMU parameter values by name.
    unzip_dir : str or Path, optional
        An extracted FMU to reuse; otherwise the FMU is extracted here and removed on :meth:`close`.
    instance_name : str
        The instance name (in error messages too).
    logging_on : bool
        Instantiate with logging on.
    """

    kind = "FMU"

    def __init__(self, fmu, parameters: dict | None, *, unzip_dir=None, instance_name: str, logging_on: bool):
        from fmpy import extract, read_model_description

        self._own_dir = unzip_dir is None
        self.unzip_dir = Path(extract(str(fmu)) if unzip_dir is None else unzip_dir)
        self.model_description = read_model_description(str(self.unzip_dir))
        self.parameters = dict(parameters or {})
        self.instance_name, self.logging_on = instance_name, logging_on
        self.session = None
        self._fresh_at = None   # the initial state of a fresh (not yet stepped) instance

    def _open(self, initial_inputs: dict, fresh_at) -> None:
        """A new, initialised instance (the previous one closed), with ``initial_inputs``.

        It is fresh at the body state ``fresh_at``.
        """
        from ..fmu.drive import SlaveSession

        self._close_session()
        self.session = SlaveSession(None, unzip_dir=self.unzip_dir, model_description=self.model_description,
                                    instance_name=self.instance_name, parameters=self.parameters,
                                    logging_on=self.logging_on)
        self.session.initialise(0.0, **initial_inputs)
        self._fresh_at = fresh_at

    def _do_step(self, dt: float) -> None:
        """doStep of ``dt``.

        ``ValueError`` with the FMU's ``last_error`` on a failed step (the FMU is then unchanged).
        """
        session = self.session
        if not session.step(dt):
            message = session.get("last_error") or "doStep failed (no message)"
            raise ValueError(f"{self.instance_name} ({self.kind}): {message}")
        self._fresh_at = None

    @property
    def time(self) -> float:
        """The instance's communication time (the master's time unit)."""
        return self.session.time

    @property
    def messages(self) -> list:
        """The FMU's log messages so far: (status, category, text) (with ``logging_on``)."""
        return self.session.messages

    def _snapshot(self):
        """(serialized FMU state, time)."""
        return self.session.serialize(), self.session.time

    def _restore(self, blob: bytes, time: float) -> None:
        """Restore a serialized FMU state and its time."""
        self.session.deserialize(blob, time)
        self._fresh_at = None

    def _close_session(self) -> None:
        """Free the current instance, if any."""
        if self.session is not None:
            self.session.close()
            self.session = None

    def close(self) -> None:
        """Free the instance and remove the extracted FMU (if this object extracted it)."""
        self._close_session()
        if self._own_dir:
            shutil.rmtree(self.unzip_dir, ignore_errors=True)
            self._own_dir = False

    def __enter__(self):
        """The component."""
        return self

    def __exit__(self, *exc) -> None:
        """Close the component."""
        self.close()


class AeroFmu(_FmuComponent):
    """``LdvmAero.fmu`` as an aerofoil component (``step(body, dt) -> Loads``, ``get/set_state``, ``reset``).

    The loads returned are :class:`~ldvm_cosim.Loads` rebuilt from the FMU's outputs (``time`` and
    ``step`` are the solver's clock and step count), the same values the Python solver returns.

    Parameters
    ----------
    fmu : str or Path
        The FMU file.
    parameters : dict, optional
        FMU parameter values by name (``pivot``, ``hinge``, ``dt``, ``n_nodes``, ...).
    initial : BodyState, optional
        The body state the instance starts at (default rest; a master's ``reset`` moves it).
    unzip_dir : str or Path, optional
        An extracted FMU to reuse.
    instance_name : str, optional
        The instance name.
    logging_on : bool, optional
        Keep the FMU's log messages (:attr:`messages`).
    """

    kind = "LdvmAero"

    def __init__(self, fmu, parameters: dict | None = None, *, initial: BodyState | None = None, unzip_dir=None,
                 instance_name: str = "aero", logging_on: bool = False):
        from ..fmu.aero.variables import VARIABLES

        super().__init__(fmu, parameters, unzip_dir=unzip_dir, instance_name=instance_name, logging_on=logging_on)
        self._outputs = [(v.name, v.source, v.type) for v in VARIABLES if v.causality == "output" and v.source]
        self._open(_inputs(initial or BodyState()), initial or BodyState())
        s = self.session
        self._vr_in = [s.vr(n) for n in MOTION_FIELDS]
        self._vr_gust = s.vr("gust_velocity")
        self._by_type = {t: ([s.vr(n) for n, _, ty in self._outputs if ty == t],
                             [src for _, src, ty in self._outputs if ty == t]) for t in ("Real", "Integer", "Boolean")}

    def reset(self, body: BodyState) -> None:
        """Start again at t = 0 with the body at ``body`` (a new instance unless a fresh one is there).

        Raises ``ValueError`` if ``body.u`` is given: the FMU has no forward-speed input.
        """
        _check_speed(body)
        if self._fresh_at != body:
            self._open(_inputs(body), body)

    def step(self, body: BodyState, dt: float, gust: float = 0.0) -> Loads:
        """Set the body state (and the gust) at the END of the step, doStep(t, dt), return the loads at t + dt.

        Parameters
        ----------
        body : BodyState
            The motion at t + dt (``u`` must be None: u_ref applies).
        dt : float
            The communication step.
        gust : float, optional
            The input ``gust_velocity``: the vertical gust reaching the leading edge at t + dt,
            positive up, in the unit of u_ref (``AeroSolver.step``'s ``gust``); default 0, still air.

        Returns
        -------
        Loads
            The loads at t + dt.

        Raises
        ------
        ValueError
            On a failed step (with the FMU's ``last_error``), or a body with a forward speed.
        """
        _check_speed(body)
        fmu = self.session.fmu
        fmu.setReal(self._vr_in + [self._vr_gust], [float(getattr(body, n)) for n in MOTION_FIELDS] + [float(gust)])
        self._do_step(dt)
        fields = {}
        for type_name, getter in (("Real", fmu.getReal), ("Integer", fmu.getInteger), ("Boolean", fmu.getBoolean)):
            vrs, sources = self._by_type[type_name]
            fields.update(zip(sources, getter(vrs)))
        fields["lev_shed"] = bool(fields["lev_shed"])
        return Loads(**fields)

    def get_state(self):
        """A snapshot (the serialized FMU state and the time)."""
        return self._snapshot()

    def set_state(self, state) -> None:
        """Restore a snapshot of :meth:`get_state`."""
        self._restore(*state)


class SectionFmu(_FmuComponent):
    """``LdvmSection.fmu`` as a structural component (the step interface of ``TypicalSection``).

    A local :class:`~ldvm_cosim.structure.TypicalSection` built from the same values (never stepped)
    provides the unit conversions the masters use (``generalised_force``, ``load_scale``,
    ``semichord``). See the module docstring for ``hold_loads`` and the masters' ``set_loads``.

    Parameters
    ----------
    fmu : str or Path
        The FMU file.
    parameters : dict, optional
        The FMU's parameter values by name (``mu``, ``a``, ..., ``speed_index``, ``alpha0``,
        ``hold_loads``, ...; the rest keep their start values).
    unzip_dir : str or Path, optional
        An extracted FMU to reuse.
    instance_name : str, optional
        The instance name.
    logging_on : bool, optional
        Keep the FMU's log messages.

    Attributes
    ----------
    model : TypicalSection
        The local section (conversions only).
    hold : bool
        The ``hold_loads`` parameter.
    load_scale : ndarray
        The model's.
    semichord : float
        b [length].
    ndof : int
        2 or 3.

    Raises
    ------
    ValueError
        On an unknown parameter name or a bad value.
    """

    kind = "LdvmSection"

    def __init__(self, fmu, parameters: dict | None = None, *, unzip_dir=None, instance_name: str = "section",
                 logging_on: bool = False):
        from ..fmu.section.parameters import hold_loads, initial_state, typical_section
        from ..fmu.section.variables import VARIABLES

        super().__init__(fmu, parameters, unzip_dir=unzip_dir, instance_name=instance_name, logging_on=logging_on)
        values = {v.name: v.start for v in VARIABLES if v.causality == "parameter"}
        unknown = sorted(set(self.parameters) - set(values))
        if unknown:
            raise ValueError(f"SectionFmu: unknown parameters {unknown}")
        values.update(self.parameters)
        self._values = values
        self.model = typical_section(values)          # conversions only; raises ValueError on bad values
        self.hold = hold_loads(values)
        self.load_scale = self.model.load_scale
        self.semichord = self.model.semichord
        self.ndof = self.model.ndof
        self._force = np.zeros(self.ndof)
        self._open({}, initial_state(values))
        s = self.session
        self._vr_in = [s.vr(n) for n in ("lift", "moment", "hinge_moment")]
        self._vr_out = [s.vr(n) for n in MOTION_FIELDS]

    # -- the StructureComponent interface ---------------------------------------------------------
    def generalised_force(self, loads) -> np.ndarray:
        """Q = [lift, moment(, hinge moment)] of ``loads`` (as ``TypicalSection.generalised_force``)."""
        return self.model.generalised_force(loads)

    @property
    def force(self) -> np.ndarray:
        """The force acting now, as the master last gave it (``set_loads`` or the last step's load)."""
        return self._force.copy()

    def set_loads(self, loads) -> None:
        """Replace the force acting now. With ``hold_loads`` it is the load the next step must use."""
        self._force = self.generalised_force(loads)

    def step(self, loads, dt: float) -> BodyState:
        """doStep(t, dt) with ``loads`` the force at t + dt; the motion at t + dt.

        Parameters
        ----------
        loads : Loads
            Loads-like, dimensional.
        dt : float
            The communication step.

        Returns
        -------
        BodyState
            The motion at t + dt.

        Raises
        ------
        ValueError
            With ``hold_loads``, when the load is not the force acting now (only the explicit master's
            "last" predictor gives that); or on a failed step.
        """
        q = self.generalised_force(loads)
        if self.hold and not np.array_equal(q, self._force):
            raise ValueError(f"{self.instance_name} (LdvmSection, hold_loads = true): the FMU holds its input load "
                             f"over the step, so it can only step with the force acting now {self._force.tolist()} "
                             f"(the 'last' predictor of the explicit master), not {q.tolist()}; build it with "
                             f"hold_loads = false for another predictor or the implicit master")
        self.session.fmu.setReal(self._vr_in, [float(x) for x in q] + [0.0] * (3 - self.ndof))
        self._do_step(dt)
        self._force = q
        return self.body_state()

    def body_state(self) -> BodyState:
        """The motion now (the FMU's outputs)."""
        return BodyState(**dict(zip(MOTION_FIELDS, self.session.fmu.getReal(self._vr_out))))

    def energy(self) -> float:
        """The FMU's ``energy`` output: structural energy per unit span [N]."""
        return float(self.session.get("energy"))

    def reset(self, body: BodyState, loads=None) -> None:
        """Start again at t = 0 at ``body`` with no force acting.

        A new instance whose initial-condition parameters are ``body`` (unless a fresh one is already
        there). ``ValueError`` if ``loads`` is nonzero (the FMU starts with no force acting) or ``body.u``
        is given.
        """
        if loads is not None and np.any(self.generalised_force(loads) != 0.0):
            raise ValueError("SectionFmu.reset: the FMU starts with no force acting; loads must be None or zero")
        _check_speed(body)
        if self._fresh_at != body:
            for n in MOTION_FIELDS:
                self.parameters[f"{n}0"] = float(getattr(body, n))
            self._open({}, body)
        self._force = np.zeros(self.ndof)

    def get_state(self):
        """A snapshot: the serialized FMU state, the time and the force the master gave."""
        blob, time = self._snapshot()
        return blob, time, self._force.copy()

    def set_state(self, state) -> None:
        """Restore a snapshot of :meth:`get_state`, the force included."""
        blob, time, force = state
        self._restore(blob, time)
        self._force = np.array(force, dtype=float)


def _inputs(body: BodyState) -> dict:
    """The motion of ``body`` as FMU inputs by name."""
    return {n: float(getattr(body, n)) for n in MOTION_FIELDS}


def _check_speed(body: BodyState) -> None:
    """``ValueError`` unless ``body.u`` is None: the aerofoil FMU has no forward-speed input (u_ref applies)."""
    if body.u is not None:
        raise ValueError("the aerofoil FMU has no forward-speed input: BodyState.u must be None (u_ref applies)")
