"""The protobuf schema of a recording, built in Python (no ``protoc`` step, no generated code).

Two messages, in the package ``ldvm_cosim.v1``:

* ``Step`` — one call of ``AeroSolver.step`` (inputs at the end of the step, every load, counts;
  the modal coordinates, rates and generalised forces as repeated fields, empty without modes);
* ``WakeSnapshot`` — the free vortices as a struct of arrays, and the deformed camber line.

The field tables below are the single source of truth. :func:`file_descriptor` turns them into a
``FileDescriptorProto``; the message classes come from a private descriptor pool (so nothing is
registered in protobuf's default pool and no ``*_pb2.py`` has to match the installed protobuf
runtime). :func:`render_proto` writes the equivalent ``.proto`` text; the committed copy
``ldvm_recording.proto`` beside this module is that text (a test keeps them equal; regenerate with
``python -c "from ldvm_cosim.recording.schema import write_proto; write_proto()"``).

Every real number is a ``double`` (float64, bit-exact round trip). Field numbers are never reused:
add new fields at the end of a table, with a new number. A recording carries its own schema (the
MCAP schema record holds the ``FileDescriptorSet``), and the reader decodes with that, so files
written by an older version stay readable.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from google.protobuf import descriptor_pb2, descriptor_pool, message_factory

__all__ = [
    "PACKAGE",
    "FILE_NAME",
    "STEP_FIELDS",
    "WAKE_FIELDS",
    "STEP_TYPE",
    "WAKE_TYPE",
    "file_descriptor",
    "file_descriptor_set_bytes",
    "message_classes",
    "render_proto",
    "write_proto",
    "PROTO_PATH",
]

PACKAGE = "ldvm_cosim.v1"
FILE_NAME = "ldvm_cosim/recording/ldvm_recording.proto"
STEP_TYPE = f"{PACKAGE}.Step"
WAKE_TYPE = f"{PACKAGE}.WakeSnapshot"
KIND_ENUM = "VortexKind"
PROTO_PATH = Path(__file__).with_name("ldvm_recording.proto")

# (name, number, proto type, repeated, comment). Units: those of the SolverConfig (non-dimensional
# by default: chord c = 1, speed U = 1, time in c/U); angles in radians. Signs: docs/formulation.md §1.
STEP_FIELDS: tuple[tuple[str, int, str, bool, str], ...] = (
    ("step", 1, "uint64", False, "solver step count after this step (Loads.step)"),
    ("t", 2, "double", False, "simulation time at the end of the step (Loads.time)"),
    ("dt", 3, "double", False, "time step asked of step() (sub-stepped by the solver if > config.dt)"),
    ("alpha", 4, "double", False, "pitch at the end of the step [rad], positive nose-up"),
    ("alpha_dot", 5, "double", False, "pitch rate [rad/time]"),
    ("h", 6, "double", False, "heave of the pivot [length], positive up"),
    ("h_dot", 7, "double", False, "heave rate [length/time]"),
    ("beta", 8, "double", False, "flap deflection [rad], positive trailing-edge down"),
    ("beta_dot", 9, "double", False, "flap rate [rad/time]"),
    ("u", 10, "double", False, "forward speed [length/time]: BodyState.u, or config.u_ref if that was None"),
    ("u_is_reference", 11, "bool", False, "true if BodyState.u was None (u = config.u_ref)"),
    ("cl", 12, "double", False, "lift coefficient, positive up"),
    ("cd", 13, "double", False, "drag coefficient, positive downstream (thrust = -cd)"),
    ("cm", 14, "double", False, "pitching moment about the pivot over q c^2, positive nose-up"),
    ("ch", 15, "double", False, "hinge moment over q c^2, positive in the +beta sense"),
    ("cn", 16, "double", False, "normal-force coefficient (body axes)"),
    ("cs", 17, "double", False, "leading-edge suction coefficient"),
    ("lesp", 18, "double", False, "leading-edge suction parameter A0"),
    ("gamma_bound", 19, "double", False, "bound circulation [length^2/time], clockwise positive"),
    ("n_tev", 20, "uint32", False, "trailing-edge vortices in the wake"),
    ("n_lev", 21, "uint32", False, "leading-edge vortices in the wake"),
    ("lift", 22, "double", False, "lift [force/span]"),
    ("drag", 23, "double", False, "drag [force/span]"),
    ("moment", 24, "double", False, "pitching moment about the pivot [force*length/span]"),
    ("hinge_moment", 25, "double", False, "hinge moment [force*length/span]"),
    ("gamma_tev", 26, "double", False, "strength of the TEV shed in this step [length^2/time]"),
    ("gamma_lev", 27, "double", False, "strength of the LEV shed in this step (0 if none)"),
    ("lev_shed", 28, "bool", False, "true if an LEV was shed in this step"),
    ("gust", 29, "double", False, "vertical gust velocity reaching the leading edge at the end of the step "
     "[length/time], positive up (the step's gust; 0 in still air; absent from recordings made before gusts)"),
    ("q", 30, "double", True, "modal coordinates q_j at the end of the step, one per mode of SolverConfig.modes in "
     "order (eta_def = c sum_j q_j phi_j(x/c), positive up) [dimensionless]; empty without modes and in recordings "
     "made before modes"),
    ("q_dot", 31, "double", True, "their rates dq_j/dt [1/time]; empty without modes"),
    ("q_force", 32, "double", True, "modal generalised forces C_Qj = integral of dCp phi_j d(x/c) over q c^2 "
     "(Loads.q_force; positive doing work when q_j grows); empty without modes"),
)

WAKE_FIELDS: tuple[tuple[str, int, str, bool, str], ...] = (
    ("step", 1, "uint64", False, "solver step count at the snapshot"),
    ("t", 2, "double", False, "simulation time at the snapshot"),
    ("x", 3, "double", True, "free-vortex x [length], inertial frame of the undisturbed fluid (foil moves in -x)"),
    ("z", 4, "double", True, "free-vortex z [length], positive up"),
    ("gamma", 5, "double", True, "free-vortex circulation [length^2/time], clockwise positive"),
    ("kind", 6, KIND_ENUM, True, "TEV or LEV"),
    ("age", 7, "double", True, "t - birth [time]"),
    ("birth", 8, "double", True, "time the vortex was shed"),
    ("camber_x", 9, "double", True, "deformed camber line at the chord nodes, LE first: x [length]"),
    ("camber_z", 10, "double", True, "deformed camber line at the chord nodes: z [length]"),
    ("has_hinge", 11, "bool", False, "true if the foil has a flap"),
    ("hinge_x", 12, "double", False, "hinge point x [length] (0 if no flap)"),
    ("hinge_z", 13, "double", False, "hinge point z [length] (0 if no flap)"),
    ("flap_x", 14, "double", True, "flap as a line: the hinge, then the chord nodes aft of it (empty if no flap)"),
    ("flap_z", 15, "double", True, "flap line z [length]"),
    ("gust_x", 16, "double", True, "the frozen gust field's points: inertial x [length], increasing (where the leading "
     "edge was when each input reached it; the solver's gust history, pruned behind the wake); empty in still air "
     "and in recordings made before gust snapshots"),
    ("gust_w", 17, "double", True, "the gust's vertical velocity at those points [length/time], positive up; between "
     "points the field is their shape-preserving cubic Hermite interpolant (docs/formulation.md section 14), "
     "downstream of the last point that point's value"),
    ("gust_upstream", 18, "double", False, "the gust upstream of the first point, in fluid the leading edge has not "
     "reached (the newest input) [length/time]"),
)

_SCALAR_TYPES = {
    "double": descriptor_pb2.FieldDescriptorProto.TYPE_DOUBLE,
    "uint64": descriptor_pb2.FieldDescriptorProto.TYPE_UINT64,
    "uint32": descriptor_pb2.FieldDescriptorProto.TYPE_UINT32,
    "bool": descriptor_pb2.FieldDescriptorProto.TYPE_BOOL,
}
_KIND_VALUES = (("TEV", 0), ("LEV", 1))  # equal to ldvm_cosim.aero.wake.TEV / LEV


def _add_message(fdp, name: str, table) -> None:
    """Add the message ``name`` with the fields of ``table`` to the file descriptor ``fdp``."""
    F = descriptor_pb2.FieldDescriptorProto
    msg = fdp.message_type.add(name=name)
    for fname, number, ftype, repeated, _ in table:
        field = msg.field.add(name=fname, number=number)
        field.label = F.LABEL_REPEATED if repeated else F.LABEL_OPTIONAL
        if ftype == KIND_ENUM:
            field.type = F.TYPE_ENUM
            field.type_name = f".{PACKAGE}.{KIND_ENUM}"
        else:
            field.type = _SCALAR_TYPES[ftype]


@lru_cache(maxsize=None)
def _file_descriptor_bytes() -> bytes:
    """The schema's ``FileDescriptorProto``, serialised deterministically (cached)."""
    fdp = descriptor_pb2.FileDescriptorProto(name=FILE_NAME, package=PACKAGE, syntax="proto3")
    enum = fdp.enum_type.add(name=KIND_ENUM)
    for name, number in _KIND_VALUES:
        enum.value.add(name=name, number=number)
    _add_message(fdp, "Step", STEP_FIELDS)
    _add_message(fdp, "WakeSnapshot", WAKE_FIELDS)
    return fdp.SerializeToString(deterministic=True)


def file_descriptor() -> descriptor_pb2.FileDescriptorProto:
    """A fresh copy of the schema's ``FileDescriptorProto``."""
    return descriptor_pb2.FileDescriptorProto.FromString(_file_descriptor_bytes())


@lru_cache(maxsize=None)
def file_descriptor_set_bytes() -> bytes:
    """The serialised ``FileDescriptorSet`` stored in each MCAP schema record (encoding "protobuf")."""
    fds = descriptor_pb2.FileDescriptorSet()
    fds.file.append(file_descriptor())
    return fds.SerializeToString(deterministic=True)


@lru_cache(maxsize=None)
def message_classes() -> dict[str, type]:
    """``{full name: message class}`` for ``Step`` and ``WakeSnapshot``, from a private pool."""
    pool = descriptor_pool.DescriptorPool()
    pool.Add(file_descriptor())
    return {
        name: message_factory.GetMessageClass(pool.FindMessageTypeByName(name))
        for name in (STEP_TYPE, WAKE_TYPE)
    }


def render_proto() -> str:
    """The schema as ``.proto`` source text (for documentation and for other languages' code)."""
    lines = [
        '// Generated by: python -c "from ldvm_cosim.recording.schema import write_proto; write_proto()"',
        "// Source of truth: ldvm_cosim/recording/schema.py (edit there, then regenerate this file).",
        "// Units: those of the SolverConfig (non-dimensional by default: c = 1, U = 1, time in c/U);",
        "// angles in radians; signs as in docs/formulation.md §1.",
        'syntax = "proto3";',
        "",
        f"package {PACKAGE};",
        "",
        f"enum {KIND_ENUM} {{",
    ]
    lines += [f"  {name} = {number};" for name, number in _KIND_VALUES]
    lines.append("}")
    for msg_name, table, doc in (
        ("Step", STEP_FIELDS, "One call of AeroSolver.step: the body state at the END of the step and the loads."),
        ("WakeSnapshot", WAKE_FIELDS, "Free vortices (struct of arrays) and the deformed camber line."),
    ):
        lines += ["", f"// {doc}", f"message {msg_name} {{"]
        for fname, number, ftype, repeated, comment in table:
            label = "repeated " if repeated else ""
            lines.append(f"  {label}{ftype} {fname} = {number};  // {comment}")
        lines.append("}")
    return "\n".join(lines) + "\n"


def write_proto(path=None) -> Path:
    """Write :func:`render_proto` to ``path`` (default: the committed ``ldvm_recording.proto``).

    Parameters
    ----------
    path : str or Path, optional
        Where to write.

    Returns
    -------
    Path
        The file written.
    """
    path = Path(path) if path is not None else PROTO_PATH
    path.write_text(render_proto(), encoding="utf-8")
    return path
