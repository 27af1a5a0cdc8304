"""The typical-section FMU's behaviour, free of any FMI machinery (what ``LdvmSection`` delegates to).

:class:`SectionAdapter` is plain Python, tested without building an FMU, and follows the aerofoil
adapter's rules (:mod:`ldvm_cosim.fmu.aero.adapter`): it never raises from its public methods; a failure
is reported to ``emit(status, message)`` (0 ok, 1 warning, 2 discard, 3 error), written to the
``last_error`` output and returned as ``False``.

Life cycle (FMI 2.0 co-simulation):

* instantiated / initialisation mode — parameters and inputs can be set; the outputs show the
  initial state given by the parameters ``alpha0`` … ``beta_dot0`` (and its energy), so that a
  master propagating values during initialisation (libcosim) gives the aerofoil its initial state
  (and the accelerations of that state under no force, the plate FMU's inputs);
* ``exit_initialisation()`` — the parameters become a :class:`~ldvm_cosim.structure.TypicalSection`
  (:func:`ldvm_cosim.fmu.section.parameters.typical_section`) at the initial state with no force
  acting. A bad parameter is logged there and makes every ``do_step`` fail with the same message;
* ``do_step(t, h)`` — the inputs ``lift``, ``moment``, ``hinge_moment`` (dimensional, the
  aerofoil's) are the force at the **end** of the step, t + h. With ``hold_loads`` (default) they
  also replace the force acting at t, i.e. they are held over the step: exactly what
  :class:`~ldvm_cosim.coupling.ExplicitStaggered` does with the "last" predictor (``set_loads`` of the
  aerofoil's answer at t, then ``step`` with that answer as the prediction at t + h). Without it the
  force at t is the end force of the previous step (an iterating master sets a new end-of-step
  estimate each iteration and rolls back with the FMU state). The outputs become the motion at
  t + h, and the accelerations ``h_ddot``, ``alpha_ddot``, ``beta_ddot`` those at t + h under the
  force then acting (the input loads): ``TypicalSection.acceleration``. A refused step (non-finite
  load, h ≤ 0, Newton failure) leaves the section as it was;
* ``get_state()`` / ``set_state()`` — an :class:`~ldvm_cosim.fmu.fmustate.FmuState` whose blob is
  ``TypicalSection.get_state()``: restoring it makes the next step bitwise identical.
"""

from __future__ import annotations

from ..adapter_base import DISCARD, STEPPING
from ..adapter_base import describe as _describe
from ..structure_adapter import StructureAdapter
from .parameters import typical_section
from .variables import ACCELERATION_NAMES, MOTION_NAMES, VARIABLES, vr_of

__all__ = ["SectionAdapter", "STATE_MAGIC"]

STATE_MAGIC = b"LDVMSEC1"   # the 8-byte tag of this FMU's serialized states

_MOTION = slice(vr_of(MOTION_NAMES[0]), vr_of(MOTION_NAMES[-1]) + 1)
assert [vr_of(n) for n in MOTION_NAMES] == list(range(_MOTION.start, _MOTION.stop))
_ACCEL = [vr_of(n) for n in ACCELERATION_NAMES]
_LIFT, _MOMENT, _HINGE = vr_of("lift"), vr_of("moment"), vr_of("hinge_moment")
_ENERGY, _STEPS, _LAST_ERROR = vr_of("energy"), vr_of("section_steps"), vr_of("last_error")


class SectionAdapter(StructureAdapter):
    """One section FMU instance's values and behaviour (see the module docstring).

    ``values`` is every variable's current value, indexed by value reference; typed get/set and
    reporting are :class:`~ldvm_cosim.fmu.adapter_base.AdapterBase`'s, the life cycle and the FMU
    state :class:`~ldvm_cosim.fmu.structure_adapter.StructureAdapter`'s.

    Parameters
    ----------
    emit : callable, optional
        ``emit(status, message)`` (0 ok, 1 warning, 2 discard, 3 error).

    Attributes
    ----------
    section : TypicalSection or None
        The section, once initialised (the base's ``component``).
    hold : bool
        The ``hold_loads`` parameter: the input loads act over the whole step.
    """

    variables = VARIABLES
    state_kind = "ldvm-cosim section FMU state"
    host_needs = "numpy"
    _build = staticmethod(typical_section)

    @property
    def section(self):
        """The :class:`~ldvm_cosim.structure.TypicalSection`, once initialised (else None)."""
        return self.component

    def _write_outputs(self, section) -> None:
        """The motion, accelerations, energy and step count of ``section`` into the outputs.

        The accelerations are ``section.acceleration`` (under the force acting now; 0 for a missing flap).
        """
        body = section.body_state()
        self.values[_MOTION] = [body.alpha, body.alpha_dot, body.h, body.h_dot, body.beta, body.beta_dot]
        accel = section.acceleration
        for j, vr in enumerate(_ACCEL):
            self.values[vr] = float(accel[j]) if j < accel.size else 0.0
        self.values[_ENERGY] = section.energy()
        self.values[_STEPS] = section.step_count

    def _preview_fallback(self) -> None:
        """Before initialisation, parameters that build no section: show the initial motion they give."""
        v = self.values
        v[_MOTION] = [float(v[vr_of(f"{n}0")]) for n in MOTION_NAMES]
        for vr in _ACCEL:
            v[vr] = 0.0
        v[_ENERGY] = 0.0

    # ------------------------------------------------------------------ stepping
    def do_step(self, current_time: float, step_size: float) -> bool:
        """One communication step; True on success (see the module docstring).

        Parameters
        ----------
        current_time : float
            t, where the instance must be [s].
        step_size : float
            h [s].

        Returns
        -------
        bool
            False on a refused step (not initialised, misplaced, non-finite load, h ≤ 0, Newton failure),
            which leaves the section as it was, with the reason logged and in ``last_error``.
        """
        section = self.section
        if section is None or self.phase != STEPPING:
            return self._refuse(current_time, step_size)
        if self._refuse_misplaced(current_time, step_size):
            return False
        v = self.values
        q = [v[_LIFT], v[_MOMENT], v[_HINGE]][: section.ndof]
        before = section.force
        try:
            if self.hold:
                section.set_loads(q)
            section.step(q, step_size)
        except Exception as exc:
            section.set_loads(before)    # step() changed nothing; undo set_loads
            inputs = ", ".join(f"{n}={v[vr_of(n)]!r}" for n in ("lift", "moment", "hinge_moment"))
            kind = "input refused" if isinstance(exc, ValueError) else "section failure"
            self._fail(DISCARD, f"doStep(t={current_time!r}, h={step_size!r}) failed: {kind}: {_describe(exc)} "
                                f"[inputs: {inputs}]; the FMU state is unchanged (still at t={self.time!r}): "
                                f"change the input and retry, or roll back")
            return False
        self._write_outputs(section)
        if v[_LAST_ERROR]:
            v[_LAST_ERROR] = ""
        self.time = current_time + step_size
        return True
