"""Variable table of the typical-section FMU (``LdvmSection.fmu``): names, types, units, references.

The same rules as the aerofoil's table (:mod:`ldvm_cosim.fmu.aero.variables`): the slave
(``interface/ldvm_cosim_section_impl.py``) registers the variables in this order, so the value
reference of a variable is its index in :data:`VARIABLES` (:func:`vr_of`; not ``FmuVariable.vr``,
which is the aerofoil's); the modelDescription completion and the section part of
``interface/VARIABLES.md`` are generated from this table. Append, never reorder.

**Name-to-name coupling.** The inputs carry exactly the names and units of the aerofoil FMU's load
outputs (``lift``, ``moment``, ``hinge_moment``) and the outputs exactly those of its inputs
(``alpha``, ``alpha_dot``, ``h``, ``h_dot``, ``beta``, ``beta_dot``), so that an SSP system connects
``aero.lift → section.lift``, ``section.alpha → aero.alpha``, and so on. The accelerations
``h_ddot``, ``alpha_ddot``, ``beta_ddot`` (appended to the table) carry the names and units of the
plate FMU's rigid-acceleration inputs (:mod:`ldvm_cosim.fmu.plate.variables`), for
``section.h_ddot → plate.h_ddot`` (``interface/systems/aero_section_plate.ssd``).

**Units and signs** are the aerofoil's (docs/formulation.md §1): with chord = u_ref = rho = 1 every value is
non-dimensional (lengths in chords, time in c/U, forces over ρU²c); α nose-up, h the heave of the
pivot positive up, β trailing edge down; lift positive up, moment about the pivot nose-up, hinge
moment in the +β sense. The structural parameters are the classical non-dimensional set of
:class:`~ldvm_cosim.structure.SectionParameters` (lengths in semichords b = c/2 from mid-chord).
"""

from __future__ import annotations

import math

from ..aero.variables import FmuVariable

__all__ = ["VARIABLES", "BY_NAME", "INPUT_NAMES", "OUTPUT_NAMES", "PARAMETER_NAMES", "MOTION_NAMES",
           "ACCELERATION_NAMES", "INITIAL_DEPENDENCIES", "vr_of"]

#: the aerofoil's inputs, in BodyState order: the section's motion outputs
MOTION_NAMES = ("alpha", "alpha_dot", "h", "h_dot", "beta", "beta_dot")
#: the plate FMU's rigid-acceleration inputs, in the section's DOF order (h, alpha, beta): outputs too
ACCELERATION_NAMES = ("h_ddot", "alpha_ddot", "beta_ddot")

_OMEGA_BETA_685 = 0.25 * math.sqrt(1.5)   # NACA Report 685-type section: ω_β = ω_h √1.5, ω_h/ω_α = 0.25


def _in(name, unit, quantity, description):
    """A Real input, start 0."""
    return FmuVariable(name, "Real", "input", "continuous", 0.0, description, unit, None, quantity)


def _out(name, source, description, type="Real", unit=None, quantity=None, display_unit=None):
    """An output (continuous if Real, else discrete) with a neutral start, read from ``source``."""
    variability = "continuous" if type == "Real" else "discrete"
    start = {"Real": 0.0, "Integer": 0, "Boolean": False, "String": ""}[type]
    return FmuVariable(name, type, "output", variability, start, description, unit, display_unit, quantity, source)


def _par(name, type, start, description, unit=None, quantity=None, display_unit=None):
    """A fixed parameter."""
    return FmuVariable(name, type, "parameter", "fixed", start, description, unit, display_unit, quantity)


VARIABLES: tuple[FmuVariable, ...] = (
    # -- inputs: the aerodynamic loads (the aerofoil FMU's outputs of the same names) -------------
    _in("lift", "N/m", "Force", "Lift per unit span, positive up (the aerofoil's lift): with hold_loads the force "
        "over the whole step, otherwise the force at the end of the step"),
    _in("moment", "N", "Torque", "Pitching moment per unit span about the pivot (elastic axis), positive nose-up"),
    _in("hinge_moment", "N", "Torque", "Hinge moment per unit span about the hinge, positive trailing edge down "
        "(the +beta sense); ignored without a flap"),
    # -- outputs: the motion at the end of the last step (the aerofoil FMU's inputs) ---------------
    _out("alpha", "alpha", "Pitch angle, positive nose-up", unit="rad", quantity="Angle", display_unit="deg"),
    _out("alpha_dot", "alpha_dot", "Pitch rate", unit="rad/s", quantity="AngularVelocity", display_unit="deg/s"),
    _out("h", "h", "Heave (plunge) of the pivot, positive up", unit="m", quantity="Length"),
    _out("h_dot", "h_dot", "Heave rate, positive up", unit="m/s", quantity="Velocity"),
    _out("beta", "beta", "Flap deflection about the hinge, positive trailing edge down (0 without a flap)",
         unit="rad", quantity="Angle", display_unit="deg"),
    _out("beta_dot", "beta_dot", "Flap deflection rate (0 without a flap)", unit="rad/s",
         quantity="AngularVelocity", display_unit="deg/s"),
    _out("energy", "energy", "Structural energy per unit span: kinetic plus strain (springs, cubic and freeplay "
         "included)", unit="N", quantity="Energy"),
    _out("section_steps", "steps", "Newmark steps taken since the start", type="Integer"),
    _out("last_error", None, "Message of the last failed doStep or refused setting ('' when the last doStep "
         "succeeded); the same text goes to the FMU log", type="String"),
    # -- parameters: the non-dimensional section (SectionParameters) ------------------------------
    _par("mu", "Real", 100.0, "Mass ratio m/(pi rho b^2), b = chord/2 (NACA 685's kappa = 1/mu)", "1"),
    _par("a", "Real", -0.5, "Elastic axis (pivot) in semichords from mid-chord, positive aft; the aerofoil's "
         "pivot is (1 + a)/2", "1"),
    _par("x_alpha", "Real", 0.25, "Centre of gravity aft of the elastic axis, semichords", "1"),
    _par("r_alpha2", "Real", 0.25, "Squared radius of gyration about the elastic axis, I_alpha/(m b^2)", "1"),
    _par("omega_h", "Real", 0.2, "Uncoupled heave frequency ratio omega_h/omega_alpha", "1"),
    _par("has_flap", "Boolean", False, "A flap degree of freedom about the hinge c (false: 2-DOF h, alpha; the "
         "flap parameters are then unused)"),
    _par("c", "Real", 0.6, "Hinge in semichords from mid-chord (with has_flap); the aerofoil's hinge is (1 + c)/2",
         "1"),
    _par("x_beta", "Real", 0.0, "Flap centre of gravity aft of the hinge, semichords, weighted by the flap's share "
         "of the mass (with has_flap)", "1"),
    _par("r_beta2", "Real", 0.0012, "Squared flap radius of gyration about the hinge, I_beta/(m b^2) (with "
         "has_flap)", "1"),
    _par("omega_beta", "Real", _OMEGA_BETA_685, "Uncoupled flap frequency ratio omega_beta/omega_alpha (with "
         "has_flap)", "1"),
    _par("zeta_h", "Real", 0.0, "Viscous damping ratio of the uncoupled heave mode", "1"),
    _par("zeta_alpha", "Real", 0.0, "Viscous damping ratio of the uncoupled pitch mode", "1"),
    _par("zeta_beta", "Real", 0.0, "Viscous damping ratio of the uncoupled flap mode (with has_flap)", "1"),
    # -- scaling: the aerofoil's c, U, rho and the speed index ------------------------------------
    _par("speed_index", "Real", 4.0, "Speed index U* = u_ref/(b omega_alpha); fixes the pitch frequency "
         "omega_alpha = u_ref/(b U*)", "1"),
    _par("chord", "Real", 1.0, "Chord c (b = c/2); the aerofoil's chord", "m", "Length"),
    _par("u_ref", "Real", 1.0, "Reference (freestream) speed; the aerofoil's u_ref", "m/s", "Velocity"),
    _par("rho", "Real", 1.0, "Fluid density; the aerofoil's rho", "kg/m3", "Density"),
    # -- nonlinear springs (0: linear) ------------------------------------------------------------
    _par("cubic_h", "Real", 0.0, "Cubic stiffening of the heave spring: g(q) = e + cubic e^3, q = h/b", "1"),
    _par("cubic_alpha", "Real", 0.0, "Cubic stiffening of the pitch spring, per rad^2", "1"),
    _par("cubic_beta", "Real", 0.0, "Cubic stiffening of the flap spring, per rad^2 (with has_flap)", "1"),
    _par("freeplay_h", "Real", 0.0, "Half-width of the heave freeplay, semichords (0: none)", "1"),
    _par("freeplay_alpha", "Real", 0.0, "Half-width of the pitch freeplay (0: none)", "rad", "Angle", "deg"),
    _par("freeplay_beta", "Real", 0.0, "Half-width of the flap freeplay (0: none; with has_flap)", "rad", "Angle",
         "deg"),
    # -- initial conditions (the state at the start time) -----------------------------------------
    _par("alpha0", "Real", 0.0, "Initial pitch angle", "rad", "Angle", "deg"),
    _par("alpha_dot0", "Real", 0.0, "Initial pitch rate", "rad/s", "AngularVelocity", "deg/s"),
    _par("h0", "Real", 0.0, "Initial heave, positive up", "m", "Length"),
    _par("h_dot0", "Real", 0.0, "Initial heave rate", "m/s", "Velocity"),
    _par("beta0", "Real", 0.0, "Initial flap deflection (must be 0 without a flap)", "rad", "Angle", "deg"),
    _par("beta_dot0", "Real", 0.0, "Initial flap rate (must be 0 without a flap)", "rad/s", "AngularVelocity",
         "deg/s"),
    # -- how the input loads enter a step ---------------------------------------------------------
    _par("hold_loads", "Boolean", True, "true: the input loads act over the whole step (they replace the force at "
         "the start and are the force at the end: the explicit staggered master with the 'last' predictor, what "
         "a master connecting the aerofoil's loads gives); false: they are the force at the end of the step only "
         "(the force at the start is the end force of the previous step): for iterating masters"),
    # -- outputs: the rigid accelerations at the end of the last step (the plate FMU's inputs) ------
    _out("h_ddot", None, "Heave acceleration of the pivot, positive up, at the end of the last step (under the "
         "force acting then: the step's end loads; before the first step under no force)", unit="m/s2",
         quantity="Acceleration"),
    _out("alpha_ddot", None, "Pitch acceleration, positive nose-up, at the end of the last step", unit="rad/s2",
         quantity="AngularAcceleration"),
    _out("beta_ddot", None, "Flap acceleration, positive trailing edge down, at the end of the last step (0 "
         "without a flap)", unit="rad/s2", quantity="AngularAcceleration"),
)

_VR = {v.name: i for i, v in enumerate(VARIABLES)}
BY_NAME: dict[str, FmuVariable] = {v.name: v for v in VARIABLES}
INPUT_NAMES = tuple(v.name for v in VARIABLES if v.causality == "input")
OUTPUT_NAMES = tuple(v.name for v in VARIABLES if v.causality == "output")
PARAMETER_NAMES = tuple(v.name for v in VARIABLES if v.causality == "parameter")
assert INPUT_NAMES == ("lift", "moment", "hinge_moment")
assert OUTPUT_NAMES[:6] == MOTION_NAMES and OUTPUT_NAMES[-3:] == ACCELERATION_NAMES


def vr_of(name: str) -> int:
    """Value reference of the section FMU's variable ``name`` (KeyError if there is none)."""
    return _VR[name]

_WHOLE_SECTION = tuple(v.name for v in VARIABLES if v.causality == "parameter" and v.name != "hold_loads")

#: output -> the parameters its value before the first step depends on (the modelDescription's
#: InitialUnknowns): the motion shows the initial conditions, the energy and the accelerations (those
#: of the initial state under no force) depend on the whole section
INITIAL_DEPENDENCIES: dict[str, tuple[str, ...]] = {
    **{n: (f"{n}0",) for n in MOTION_NAMES},
    "energy": _WHOLE_SECTION,
    **{n: _WHOLE_SECTION for n in ACCELERATION_NAMES},
}
