"""``ldvm-cosim fmu`` — build, check and document the FMI 2.0 co-simulation FMUs.

Two FMUs: ``LdvmAero.fmu`` (the LDVM aerofoil, ``--model aero``, the default) and
``LdvmSection.fmu`` (the typical section, ``--model section``); ``--model all`` builds both.

* ``ldvm-cosim fmu build [--model aero|section|all] [-o PATH] [--no-bundle] [--no-validate]`` builds
  the FMU (default ``interface/build/<identifier>.fmu``) with pythonfmu 0.7.0, completes its
  modelDescription and runs the validation; exit code 0 when it validates, 1 when it does not
  (with ``--model all``, ``-o`` is a folder);
* ``ldvm-cosim fmu validate [PATH]`` runs fmpy's validation and the project's own checks (for the
  model the FMU says it is); exit code 1 and one line per problem if any;
* ``ldvm-cosim fmu variables [--model aero|section] [--write]`` prints a variable table (Markdown),
  or rewrites the generated parts of ``interface/VARIABLES.md`` (every variable table).

Needs the ``fmu`` extra (``pip install 'ldvm-cosim[fmu]'``: pythonfmu 0.7.0 and fmpy).
"""

from __future__ import annotations

import sys
from pathlib import Path

__all__ = ["register", "build", "validate", "variables"]


def register(subparsers) -> None:
    """Add the ``fmu`` subcommand and its actions (build, validate, variables) to ``subparsers``.

    Parameters
    ----------
    subparsers : argparse subparsers
        The ``ldvm-cosim`` subcommands.
    """
    p = subparsers.add_parser(
        "fmu",
        help="build and check the FMI 2.0 co-simulation FMUs (LdvmAero.fmu, LdvmSection.fmu)",
        description="Build, validate and document the LdvmAero (aerofoil) and LdvmSection (typical section) "
                    "FMUs (FMI 2.0 co-simulation, pythonfmu 0.7.0).",
    )
    sub = p.add_subparsers(dest="fmu_command", metavar="ACTION")
    p.set_defaults(func=lambda args: (p.print_help(), 2)[1])

    b = sub.add_parser("build", help="build an FMU",
                       description="Build LdvmAero.fmu (default), LdvmSection.fmu, LdvmPlate.fmu or all three, and "
                                   "validate them.")
    b.add_argument("--model", choices=("aero", "section", "plate", "all"), default="aero",
                   help="which FMU: the aerofoil (default), the typical section, the flexible plate, or all")
    b.add_argument("-o", "--output", metavar="PATH", default=None,
                   help="the .fmu file (or a folder; a folder with --model all) to write; default "
                        "interface/build/<LdvmAero|LdvmSection|LdvmPlate>.fmu")
    b.add_argument("--no-bundle", action="store_true",
                   help="do not bundle the ldvm_cosim source into the FMU (the host's installed package is used)")
    b.add_argument("--no-validate", action="store_true", help="skip the validation")
    b.add_argument("--no-precompile", action="store_true",
                   help="do not ship numba's cache of the bundled solver (a fresh extraction then compiles it "
                        "on its first step, about a minute)")
    b.set_defaults(func=build)

    v = sub.add_parser("validate", help="validate an FMU",
                       description="Run fmpy's validation and the project's checks on an FMU.")
    v.add_argument("fmu", nargs="?", default=None, help="the .fmu file; default interface/build/LdvmAero.fmu")
    v.set_defaults(func=validate)

    t = sub.add_parser("variables", help="print the variable table",
                       description="Print the FMU's variable table as Markdown.")
    t.add_argument("--model", choices=("aero", "section", "plate"), default="aero", help="which FMU's table to print")
    t.add_argument("--write", action="store_true", help="rewrite every variable table in interface/VARIABLES.md")
    t.set_defaults(func=variables)


def build(args) -> int:
    """``ldvm-cosim fmu build``: build the FMU(s) and validate them.

    Parameters
    ----------
    args : argparse.Namespace
        ``model``, ``output``, ``no_bundle``, ``no_validate``, ``no_precompile``.

    Returns
    -------
    int
        0 when every FMU validates (or validation is skipped), 1 when one does not.

    Raises
    ------
    ValueError
        With ``--model all`` and an ``-o`` ending in ``.fmu`` (it must be a folder).
    """
    from ..fmu.build import build_fmu

    models = ("aero", "section", "plate") if getattr(args, "model", "aero") == "all" else (getattr(args, "model", "aero"),)
    output = args.output
    if len(models) > 1 and output is not None:
        output = Path(output)
        if output.suffix == ".fmu":
            raise ValueError(f"--model all: -o {output} must be a folder (both FMUs are written there)")
        output.mkdir(parents=True, exist_ok=True)
    status = 0
    for model in models:
        precompile = not getattr(args, "no_precompile", False)
        if model == "aero" and precompile and not args.no_bundle:
            print("building LdvmAero.fmu: compiling the bundled solver for its numba cache (about 20 s) ...",
                  file=sys.stderr, flush=True)
        path = build_fmu(output, model=model, bundle_package=not args.no_bundle, precompile=precompile)
        print(f"built {path} ({path.stat().st_size / 1024:.0f} KiB)")
        if not args.no_validate:
            status = max(status, _report(path))
    return status


def validate(args) -> int:
    """``ldvm-cosim fmu validate``: fmpy's validation and the project's checks.

    Parameters
    ----------
    args : argparse.Namespace
        ``fmu``: the file (default ``interface/build/LdvmAero.fmu``).

    Returns
    -------
    int
        0 when valid, 1 with one line per problem on stderr.

    Raises
    ------
    FileNotFoundError
        If there is no such FMU.
    """
    from ..fmu.build import DEFAULT_FMU_PATH

    path = Path(args.fmu) if args.fmu else DEFAULT_FMU_PATH
    if not path.exists():
        raise FileNotFoundError(f"no such FMU: {path} (build it with: ldvm-cosim fmu build)")
    return _report(path)


def _report(path) -> int:
    """Validate ``path`` and print the result; 0 when valid, 1 with the problems on stderr."""
    from ..fmu.validate import validate_fmu

    problems = validate_fmu(path)
    if problems:
        print(f"{path}: {len(problems)} problem(s)", file=sys.stderr)
        for problem in problems:
            print(f"- {problem}", file=sys.stderr)
        return 1
    print(f"{path}: valid (fmpy validation and project checks)")
    return 0


def variables(args) -> int:
    """``ldvm-cosim fmu variables``: print a variable table (Markdown), or rewrite ``interface/VARIABLES.md``.

    Parameters
    ----------
    args : argparse.Namespace
        ``model`` ("aero" or "section") and ``write``.

    Returns
    -------
    int
        0.
    """
    from ..fmu.docs import write_variables_md
    from ..fmu.aero.variables import markdown_table

    if args.write:
        path = write_variables_md()
        print(f"updated {path}")
    elif getattr(args, "model", "aero") == "section":
        from ..fmu.section.variables import VARIABLES

        sys.stdout.write(markdown_table(VARIABLES))
    elif getattr(args, "model", "aero") == "plate":
        from ..fmu.plate.variables import VARIABLES

        sys.stdout.write(markdown_table(VARIABLES))
    else:
        sys.stdout.write(markdown_table())
    return 0
