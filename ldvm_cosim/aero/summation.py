"""Sums in compiled code with numpy's rounding.

:func:`pairwise_sum` is ``np.sum`` of a contiguous float64 array, to the bit (numba's own
``np.sum`` adds left to right, which rounds differently).
"""

from __future__ import annotations

import numpy as np
from .jit import njit

__all__ = ["pairwise_sum"]


@njit(cache=True)
def _block_sum(a, lo, n):
    """numpy's sum of a[lo:lo + n] for n ≤ 128: 8 partial sums, combined pairwise, then the rest.

    Parameters
    ----------
    a : ndarray of float64
        The array.
    lo : int
        First index of the range.
    n : int
        Length of the range, at most 128.

    Returns
    -------
    float
        The sum, with numpy's rounding (below 8 elements, left to right).
    """
    if n < 8:
        res = 0.0
        for i in range(lo, lo + n):
            res += a[i]
        return res
    r0, r1, r2, r3 = a[lo], a[lo + 1], a[lo + 2], a[lo + 3]
    r4, r5, r6, r7 = a[lo + 4], a[lo + 5], a[lo + 6], a[lo + 7]
    i = 8
    m = n - n % 8
    while i < m:
        j = lo + i
        r0 += a[j]
        r1 += a[j + 1]
        r2 += a[j + 2]
        r3 += a[j + 3]
        r4 += a[j + 4]
        r5 += a[j + 5]
        r6 += a[j + 6]
        r7 += a[j + 7]
        i += 8
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < n:
        res += a[lo + i]
        i += 1
    return res


@njit(cache=True)
def pairwise_sum(a):
    """Σ a in numpy's order, so that the result has the same bits as ``np.sum``.

    Parameters
    ----------
    a : ndarray of float64
        A contiguous 1-D array.

    Returns
    -------
    float
        ``np.sum(a)``, to the bit.

    Notes
    -----
    numpy's order for a contiguous float64 array: blocks of up to 128 elements summed by
    :func:`_block_sum`, larger ranges halved at a multiple of 8 and the halves added. The halving is
    walked with an explicit stack (numba cannot cache a recursive function).
    """
    n = a.shape[0]
    if n <= 128:
        return _block_sum(a, 0, n)
    lo_s = np.empty(64, dtype=np.int64)  # ranges to sum: start, length, how far along (0, 1, 2)
    n_s = np.empty(64, dtype=np.int64)
    stage = np.empty(64, dtype=np.int64)
    vals = np.empty(64)  # finished partial sums, in order
    sp, vp = 0, 0
    lo_s[0], n_s[0], stage[0] = 0, n, 0
    while sp >= 0:
        lo, m = lo_s[sp], n_s[sp]
        if m <= 128:
            vals[vp] = _block_sum(a, lo, m)
            vp += 1
            sp -= 1
            continue
        n2 = m // 2
        n2 -= n2 % 8
        if stage[sp] == 0:  # the first half
            stage[sp] = 1
            sp += 1
            lo_s[sp], n_s[sp], stage[sp] = lo, n2, 0
        elif stage[sp] == 1:  # the second half
            stage[sp] = 2
            sp += 1
            lo_s[sp], n_s[sp], stage[sp] = lo + n2, m - n2, 0
        else:  # both halves done: their sum
            vals[vp - 2] = vals[vp - 2] + vals[vp - 1]
            vp -= 1
            sp -= 1
    return vals[0]
