"""Block-arrow linear algebra for networks of control volumes (no physics).

A network Jacobian is *block-arrow*: nodes are grouped in blocks (which only couple among
themselves) plus a few *border* nodes coupled to everything. This module stores such a
matrix (:class:`BlockLayout`, :func:`add_entry`, :func:`add_branch`), clears it and solves
it: each block is factorised by banded Gaussian elimination and the border by the Schur
complement. The network integrator that uses it is :mod:`gearpump.lp.integrator`.
Knows nothing about pumps or fluids.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit


@njit(cache=True)
def add_entry(row, col, val, node_block, node_local, n_states, jb, cb, db, ee):
    """Add one value to the Jacobian entry ``J[row, col]`` in the block-arrow storage.

    Columns of boundary nodes (``col >= n_states``, fixed pressures) are dropped. Pure
    storage: the entry goes to ``jb`` (row and column in one block), ``cb`` (block row,
    border column), ``db`` (border row, block column) or ``ee`` (border row and column).

    Parameters
    ----------
    row, col : int
        Global node indices of the entry [-].
    val : float
        The value added [units of J].
    node_block : ndarray
        Block of every node (n_states,) [-], -1 for a border node.
    node_local : ndarray
        Index of every node (n_states,) [-] in its block, or in the border.
    n_states : int
        Number of unknown nodes; higher indices are boundary nodes.
    jb : ndarray
        Diagonal blocks (nb, m, m) [units of J], added to in place.
    cb : ndarray
        Block-to-border columns (nb, m, nbord) [units of J], added to in place.
    db : ndarray
        Border-to-block rows (nb, nbord, m) [units of J], added to in place.
    ee : ndarray
        Border-border corner (nbord, nbord) [units of J], added to in place.
    """
    if col >= n_states:
        return
    br = node_block[row]
    bc = node_block[col]
    if br >= 0 and bc >= 0:
        jb[br, node_local[row], node_local[col]] += val
    elif br >= 0:
        cb[br, node_local[row], node_local[col]] += val
    elif bc >= 0:
        db[bc, node_local[row], node_local[col]] += val
    else:
        ee[node_local[row], node_local[col]] += val


@njit(cache=True)
def add_branch(a, b, dma, dmb, node_block, node_local, n_states, jb, cb, db, ee):
    r"""Add the Jacobian of one branch carrying a mass flow from node ``a`` to node ``b``.

    With the residual of each node :math:`R = \text{storage} - \text{inflow}/\omega`, the
    branch flow :math:`\dot m(P_a, P_b)` leaves ``a`` and enters ``b``: row ``a`` gets
    :math:`+\partial\dot m/\partial P` and row ``b`` gets :math:`-\partial\dot m/\partial P`
    in the columns ``a`` and ``b`` (rows and columns of boundary nodes are dropped). No
    physics: the caller gives the derivatives.

    Parameters
    ----------
    a, b : int
        Global indices of the upstream and downstream nodes [-].
    dma, dmb : float
        :math:`\partial\dot m/\partial P_a` and :math:`\partial\dot m/\partial P_b`,
        already divided by :math:`\omega` [units of J].
    node_block, node_local : ndarray
        The layout of :func:`add_entry` [-].
    n_states : int
        Number of unknown nodes; higher indices are boundary nodes.
    jb, cb, db, ee : ndarray
        The block-arrow storage of :func:`add_entry` [units of J], added to in place.
    """
    if a < n_states:
        add_entry(a, a, dma, node_block, node_local, n_states, jb, cb, db, ee)
        add_entry(a, b, dmb, node_block, node_local, n_states, jb, cb, db, ee)
    if b < n_states:
        add_entry(b, a, -dma, node_block, node_local, n_states, jb, cb, db, ee)
        add_entry(b, b, -dmb, node_block, node_local, n_states, jb, cb, db, ee)


@njit(cache=True)
def _lu_solve_inplace(a, rhs, lower, upper):
    """Solve a x = rhs (several columns) by Gaussian elimination with partial pivoting.

    ``a`` and ``rhs`` are overwritten, the solution is left in ``rhs``.

    ``a`` is banded: ``a[i, j] = 0`` for ``i - j > lower`` or ``j - i > upper`` (pass
    ``m - 1`` for a dense matrix). With partial pivoting the multipliers stay within
    ``lower`` rows and U within ``lower + upper`` columns of the diagonal (Golub & Van Loan,
    *Matrix Computations*, §4.3.5), so the work is O(m lower (lower + upper)), not O(m^3).
    """
    m = a.shape[0]
    ncol = rhs.shape[1]
    reach = lower + upper
    for k in range(m):
        rows_end = min(m, k + lower + 1)
        cols_end = min(m, k + reach + 1)
        piv = k
        best = abs(a[k, k])
        for u in range(k + 1, rows_end):
            if abs(a[u, k]) > best:
                best = abs(a[u, k])
                piv = u
        if piv != k:
            for c in range(k, cols_end):
                tmp = a[k, c]
                a[k, c] = a[piv, c]
                a[piv, c] = tmp
            for c in range(ncol):
                tmp = rhs[k, c]
                rhs[k, c] = rhs[piv, c]
                rhs[piv, c] = tmp
        inv = 1.0 / a[k, k]
        for u in range(k + 1, rows_end):
            f = a[u, k] * inv
            if f != 0.0:
                for c in range(k + 1, cols_end):
                    a[u, c] -= f * a[k, c]
                for c in range(ncol):
                    rhs[u, c] -= f * rhs[k, c]
    for k in range(m - 1, -1, -1):
        inv = 1.0 / a[k, k]
        cols_end = min(m, k + reach + 1)
        for c in range(ncol):
            acc = rhs[k, c]
            for u in range(k + 1, cols_end):
                acc -= a[k, u] * rhs[u, c]
            rhs[k, c] = acc * inv


@njit(cache=True)
def clear_blocks(jb, block_size, block_band):
    """Zero what the assembly and the in-place banded factorisation of the blocks touch.

    The diagonals from ``-band`` to ``+2 band`` of each block: partial pivoting widens U to
    twice the band (Golub & Van Loan, *Matrix Computations*, §4.3.5).

    Parameters
    ----------
    jb : ndarray
        Diagonal blocks (nb, m, m) [units of J], zeroed in place on those diagonals.
    block_size : ndarray
        Nodes in each block (nb,) [-].
    block_band : ndarray
        Half-bandwidth of each block (nb,) [-] (``size - 1``: dense).
    """
    for blk in range(jb.shape[0]):
        m = block_size[blk]
        band = min(block_band[blk], m - 1)
        for i in range(m):
            for j in range(max(0, i - band), min(m, i + 2 * band + 1)):
                jb[blk, i, j] = 0.0


@njit(cache=True)
def solve_block_arrow(jb, cb, db, ee, r, block_nodes, block_size, block_band, border_nodes,
                       dx):
    r"""Solve :math:`J\,dx = r` for the block-arrow Jacobian by the Schur complement.

    With the blocks :math:`A_b` (``jb``), their border columns :math:`C_b` (``cb``), border
    rows :math:`D_b` (``db``) and corner :math:`E` (``ee``), each block is factorised once
    (banded Gaussian elimination with partial pivoting, half-bandwidth ``block_band[blk]``
    in its local order) and

    .. math::
        \Bigl(E - \sum_b D_b A_b^{-1} C_b\Bigr) x_E = r_E - \sum_b D_b A_b^{-1} r_b,
        \qquad x_b = A_b^{-1}(r_b - C_b x_E)

    (Golub & Van Loan, *Matrix Computations*, §4.3.5 and the Schur complement of a bordered
    system). The blocks ``jb`` are overwritten by their factors.

    Parameters
    ----------
    jb : ndarray
        Diagonal blocks (nb, m, m) [units of J]; factorised in place.
    cb : ndarray
        Block-to-border columns (nb, m, nbord) [units of J].
    db : ndarray
        Border-to-block rows (nb, nbord, m) [units of J].
    ee : ndarray
        Border corner (nbord, nbord) [units of J].
    r : ndarray
        Right-hand side (n_states,) [units of r].
    block_nodes : ndarray
        Global node of each block's local index (nb, m) [-].
    block_size : ndarray
        Nodes in each block (nb,) [-].
    block_band : ndarray
        Half-bandwidth of each block (nb,) [-].
    border_nodes : ndarray
        Global index of each border node (nbord,) [-].
    dx : ndarray
        Solution (n_states,) [units of r / units of J], written in place.
    """
    nb = jb.shape[0]
    nbord = ee.shape[0]
    s = ee.copy()
    rs = np.empty(nbord)
    for k in range(nbord):
        rs[k] = r[border_nodes[k]]
    ys = np.empty((nb, block_nodes.shape[1]))
    zs = np.empty((nb, block_nodes.shape[1], nbord))
    for blk in range(nb):
        m = block_size[blk]
        a = jb[blk, :m, :m]          # factorised in place: it is rebuilt every iteration
        rhs = np.empty((m, 1 + nbord))
        for u in range(m):
            rhs[u, 0] = r[block_nodes[blk, u]]
            for k in range(nbord):
                rhs[u, 1 + k] = cb[blk, u, k]
        band = min(block_band[blk], m - 1)
        _lu_solve_inplace(a, rhs, band, band)
        sol = rhs
        for u in range(m):
            ys[blk, u] = sol[u, 0]
            for k in range(nbord):
                zs[blk, u, k] = sol[u, 1 + k]
        for k in range(nbord):
            acc = 0.0
            for u in range(m):
                acc += db[blk, k, u] * sol[u, 0]
            rs[k] -= acc
            for l2 in range(nbord):
                acc = 0.0
                for u in range(m):
                    acc += db[blk, k, u] * sol[u, 1 + l2]
                s[k, l2] -= acc
    xb = np.linalg.solve(s, rs) if nbord > 0 else np.empty(0)
    for k in range(nbord):
        dx[border_nodes[k]] = xb[k]
    for blk in range(nb):
        m = block_size[blk]
        for u in range(m):
            acc = ys[blk, u]
            for k in range(nbord):
                acc -= zs[blk, u, k] * xb[k]
            dx[block_nodes[blk, u]] = acc


class BlockLayout(NamedTuple):
    """The block-arrow layout of a network Jacobian (integer index arrays).

    Attributes
    ----------
    node_block : ndarray
        Block of every node (n_states,) [-]; -1 for a border node.
    node_local : ndarray
        Index of every node (n_states,) [-] in its block's local order, or in the border.
    block_nodes : ndarray
        Global node of each block's local index (nb, m) [-].
    block_size : ndarray
        Nodes in each block (nb,) [-].
    block_band : ndarray
        Half-bandwidth of each block in its local order (nb,) [-] (``size - 1``: dense).
    border_nodes : ndarray
        Global index of each border node (nbord,) [-].
    """

    node_block: np.ndarray
    node_local: np.ndarray
    block_nodes: np.ndarray
    block_size: np.ndarray
    block_band: np.ndarray
    border_nodes: np.ndarray



__all__ = ["BlockLayout", "add_branch", "add_entry", "clear_blocks", "solve_block_arrow"]
