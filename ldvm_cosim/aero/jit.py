"""Where the package's compiled (numba) code is cached, and the decorator that compiles it.

Every compiled function of the package is declared with :func:`njit` instead of ``numba.njit``.
It is numba's ``njit`` with one difference: when ``cache=True``, numba's cache for that function
goes to :func:`cache_dir`, not to a ``__pycache__`` folder beside the source. An installed package
is then never a place the program writes to: site-packages may be read-only (a system install, a
container image) or shared by several users, and files that pip did not install would outlive an
uninstall (a folder with no ``__init__.py`` left behind in site-packages shadows a later editable
install of the package as an empty namespace package).

The folder, in this order of precedence:

1. the package's own ``__pycache__`` folders when the package is a bundle that ships its cache
   (the FMU's copy of the solver, marked by a file named :data:`IN_TREE_MARKER` in the package's
   top folder): the bundle's cache was compiled when it was built;
2. ``NUMBA_CACHE_DIR`` if the user set it (numba's own setting, read when numba is imported);
3. otherwise the platform's per-user cache folder (``platformdirs.user_cache_dir``), subfolder
   ``numba``: ``~/.cache/ldvm-cosim/numba`` on Linux (``$XDG_CACHE_HOME`` if set),
   ``~/Library/Caches/ldvm-cosim/numba`` on macOS, ``%LOCALAPPDATA%\\ldvm-cosim\\Cache\\numba`` on
   Windows.

Inside it numba keeps one subfolder per source folder (a hash of its path) and keys each entry by
the source file's content, so several installs and versions share the folder without mixing.

The choice applies to this package's functions only: numba's process-wide setting is changed for
the duration of each decoration (numba picks a function's cache folder when it is decorated) and
restored at once, so other numba users in the same process, an FMU host's for instance, keep theirs.
"""

from __future__ import annotations

import contextlib
import os
import shutil
from pathlib import Path

import numba as nb
from numba.core import config as _numba_config

__all__ = ["njit", "cache_dir", "clear_cache", "IN_TREE_MARKER", "APP_NAME"]

APP_NAME = "ldvm-cosim"
IN_TREE_MARKER = "NUMBA_CACHE_IN_TREE"


def package_dir() -> Path:
    """The folder of this copy of the ``ldvm_cosim`` package.

    Returns
    -------
    Path
        The resolved ``ldvm_cosim`` folder (where :data:`IN_TREE_MARKER` is looked for).
    """
    return Path(__file__).resolve().parent.parent


def _bundled() -> bool:
    """Whether this copy of the package ships its own compiled cache (see :data:`IN_TREE_MARKER`)."""
    return (package_dir() / IN_TREE_MARKER).is_file()


def cache_dir() -> Path | None:
    """The folder numba caches this package's compiled functions in.

    Returns
    -------
    Path or None
        ``None`` means the package's own ``__pycache__`` folders (a bundle that ships its cache);
        otherwise ``NUMBA_CACHE_DIR`` if set, else the per-user cache folder. See the module
        docstring for the order of precedence.
    """
    if _bundled():
        return None
    user_set = os.environ.get("NUMBA_CACHE_DIR", "")
    if user_set:
        return Path(user_set)
    import platformdirs

    return Path(platformdirs.user_cache_dir(APP_NAME, appauthor=False)) / "numba"


@contextlib.contextmanager
def _numba_cache_dir(folder: Path | None):
    """Point numba's cache at ``folder`` (``None``: in-tree) while a function is decorated."""
    saved = _numba_config.CACHE_DIR
    _numba_config.CACHE_DIR = "" if folder is None else str(folder)
    try:
        yield
    finally:
        _numba_config.CACHE_DIR = saved


def njit(*args, **options):
    """``numba.njit`` whose cache (``cache=True``) lives in :func:`cache_dir`.

    Parameters
    ----------
    *args : callable, optional
        Only for the bare ``@njit`` form: the function to compile.
    **options
        numba's ``njit`` options (``cache``, ``fastmath``, ``parallel``, ...), as keywords.

    Returns
    -------
    callable
        The decorator (or, in the bare form, the compiled function).

    Raises
    ------
    TypeError
        If positional arguments other than the bare form's function are given (signatures are not
        used here).

    Notes
    -----
    Used as ``@njit(cache=True, ...)`` with numba's options; the bare ``@njit`` form also works.
    Without ``cache=True`` it is ``numba.njit`` unchanged.
    """
    if args and callable(args[0]) and len(args) == 1 and not options:
        return njit()(args[0])
    if args:
        raise TypeError("njit: give numba's options as keywords (signatures are not used here)")

    def decorate(func):
        if not options.get("cache", False):
            return nb.njit(**options)(func)
        with _numba_cache_dir(cache_dir()):
            return nb.njit(**options)(func)

    return decorate


def clear_cache() -> tuple[Path | None, int]:
    """Delete this package's compiled cache.

    Returns
    -------
    folder : Path or None
        The cache folder (``None``: a bundle's in-tree cache, which is left alone).
    n_removed : int
        The number of files removed (0 for a bundle or a missing folder).

    Notes
    -----
    Needed after editing a compiled module by hand: numba checks only the source file of each
    cached function, so a function compiled into another module's cached code keeps the old
    version. In the package's own per-user folder everything goes (other installs and versions
    included: they recompile once); in a folder the user chose (``NUMBA_CACHE_DIR``) only the
    subfolders of this install's sources. A bundle's in-tree cache is left alone (``None``, 0).
    """
    folder = cache_dir()
    if folder is None or not folder.is_dir():
        return folder, 0
    if os.environ.get("NUMBA_CACHE_DIR", ""):
        from numba.core.caching import _CacheLocator

        sources = {p.parent for p in package_dir().rglob("*.py")}
        targets = [folder / _CacheLocator.get_suitable_cache_subpath(str(d / "x.py")) for d in sources]
    else:
        targets = [folder]
    n = 0
    for target in targets:
        if target.is_dir():
            n += sum(1 for p in target.rglob("*") if p.is_file())
            shutil.rmtree(target)
    return folder, n
