"""A nonlinear program built from named blocks, solved by IPOPT with exact sparse Jacobians.

A :class:`Problem` holds variables (named blocks with bounds and a guess), constraints and cost
terms. Every constraint and cost is a function of a few variable blocks that returns its value
and its dense Jacobian with respect to each of those blocks; the problem assembles them into
one sparse Jacobian whose structure is the union of the declared blocks. The functions are
written against Pinocchio's analytical derivatives (:mod:`pinleg.optimize.derivatives`); a
finite-difference Jacobian is never taken silently (:func:`check_derivatives` compares the two,
the tests call it on every transcription).

:func:`solve` runs IPOPT (``cyipopt``) with the Hessian of :meth:`Problem.hessian_values`
(forward differences of the exact first derivatives; the option
``hessian_approximation="limited-memory"`` selects IPOPT's quasi-Newton instead) and returns
a :class:`Solution` carrying the solver's status, iterations, wall time and the largest
constraint violation; a run that does not converge raises
:class:`~pinleg.exceptions.OptimizationFailed`, which keeps the last iterate.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import cast

import numpy as np

from pinleg._api import keyword_only
from pinleg.exceptions import InvalidInput, MissingDependency, OptimizationFailed, UnknownName

#: ``fn(*blocks) -> (value (m,), [∂value/∂block (m, n_block) for each block])``.
BlockFn = Callable[..., tuple[np.ndarray, Sequence[np.ndarray]]]
#: ``fn(*blocks) -> (value, [∂value/∂block (n_block,) for each block])``.
ScalarFn = Callable[..., tuple[float, Sequence[np.ndarray]]]
#: ``hessian(weights, *blocks) -> Σ_i weights_i ∇²value_i`` over the blocks' concatenated
#: variables, dense ``(n, n)``: exact second derivatives a term may give instead of the
#: finite differences of its first derivatives (``weights``: the constraint's multipliers,
#: or the cost's factor).
HessFn = Callable[..., np.ndarray]

#: IPOPT statuses that count as converged: solved, solved to the acceptable level.
CONVERGED = (0, 1)


@dataclass(frozen=True)
class Var:
    """A block of decision variables.

    Attributes:
        name: Unique name (``"q[3]"``, ``"T"``).
        index: Positions of the block in the decision vector.
        shape: Shape of the block as the functions see it.
    """

    name: str
    index: np.ndarray
    shape: tuple[int, ...]

    @property
    def size(self) -> int:
        """Number of scalars in the block."""
        return len(self.index)


@dataclass(frozen=True)
class Constraint:
    """``lower ≤ fn(blocks) ≤ upper`` (equality where they are equal)."""

    name: str
    blocks: tuple[Var, ...]
    size: int
    fn: BlockFn
    lower: np.ndarray
    upper: np.ndarray
    #: Positions in ``blocks`` of the blocks the function is nonlinear in: once they are
    #: fixed it is affine, jointly, in all the others (the Hessian skips those pairs).
    nonlinear: tuple[int, ...] = ()
    #: Its exact Hessian (:data:`HessFn`), or None for finite differences of ``fn``'s.
    hessian: HessFn | None = None


@dataclass(frozen=True)
class Cost:
    """A term ``weight · fn(blocks)`` of the objective."""

    name: str
    blocks: tuple[Var, ...]
    fn: ScalarFn
    weight: float = 1.0
    #: Its exact Hessian (:data:`HessFn`), or None for finite differences of ``fn``'s.
    hessian: HessFn | None = None


@dataclass(frozen=True)
class _TermPlan:
    """What :meth:`Problem.hessian_values` needs of a term, computed once with the layout."""

    spans: tuple[tuple[int, int, tuple[int, ...]], ...]  # each block's slice and shape
    distinct: bool  # no variable given twice
    rows: slice | None  # a constraint's rows among the multipliers (None: a cost)
    shapes: tuple[tuple[int, int], ...]  # a constraint's Jacobian block shapes
    colpos: np.ndarray  # each Hessian entry's column among the differenced columns


@dataclass
class Problem:
    """A nonlinear program of named variable blocks, constraints and cost terms."""

    variables: dict[str, Var] = field(default_factory=dict)
    constraints: list[Constraint] = field(default_factory=list)
    costs: list[Cost] = field(default_factory=list)
    _lower: list[np.ndarray] = field(default_factory=list, repr=False)
    _upper: list[np.ndarray] = field(default_factory=list, repr=False)
    _guess: list[np.ndarray] = field(default_factory=list, repr=False)
    _n: int = 0
    _order: dict[str, int] = field(default_factory=dict, repr=False)
    #: IPOPT options this problem wants over :data:`DEFAULT_OPTIONS` (a caller's override).
    options: dict[str, object] = field(default_factory=dict)

    # -- building -------------------------------------------------------------------------
    def variable(
        self,
        name: str,
        shape: int | tuple[int, ...],
        lower: float | np.ndarray = -np.inf,
        upper: float | np.ndarray = np.inf,
        guess: float | np.ndarray = 0.0,
    ) -> Var:
        """Add a block of variables with bounds and an initial guess."""
        if name in self.variables:
            raise InvalidInput("variable", f"{name!r} is already defined")
        shape = (shape,) if isinstance(shape, int) else tuple(shape)
        size = int(np.prod(shape))
        lo = np.broadcast_to(np.asarray(lower, dtype=float), shape).ravel().copy()
        hi = np.broadcast_to(np.asarray(upper, dtype=float), shape).ravel().copy()
        x0 = np.broadcast_to(np.asarray(guess, dtype=float), shape).ravel().copy()
        if np.any(lo > hi):
            raise InvalidInput("bounds", f"variable {name!r} has lower > upper")
        var = Var(name, np.arange(self._n, self._n + size), shape)
        self._n += size
        self.variables[name] = var
        self._lower.append(lo)
        self._upper.append(hi)
        self._guess.append(np.clip(x0, lo, hi))
        return var

    def constrain(
        self,
        name: str,
        blocks: Sequence[Var],
        size: int,
        fn: BlockFn,
        lower: float | np.ndarray = 0.0,
        upper: float | np.ndarray = 0.0,
        linear: Sequence[int] = (),
        *,
        hessian: HessFn | None = None,
    ) -> Constraint:
        """Add ``lower ≤ fn(*blocks) ≤ upper`` (an equality by default).

        ``linear``: positions in ``blocks`` of blocks in which ``fn`` is jointly affine once
        the others are fixed (``rnea(q, v, a) − Sᵀτ − J(q)ᵀμ`` is affine in ``(a, τ, μ)``);
        the Hessian skips their pairs. A wrong declaration gives a wrong Hessian, which
        :func:`check_derivatives` reports with ``hessian=True``. ``hessian``: the term's
        exact second derivatives (:data:`HessFn`), checked the same way.
        """
        lo = np.broadcast_to(np.asarray(lower, dtype=float), (size,)).copy()
        hi = np.broadcast_to(np.asarray(upper, dtype=float), (size,)).copy()
        nonlinear = tuple(i for i in range(len(blocks)) if i not in set(linear))
        con = Constraint(name, tuple(blocks), size, fn, lo, hi, nonlinear, hessian)
        self.constraints.append(con)
        return con

    def minimize(
        self,
        name: str,
        blocks: Sequence[Var],
        fn: ScalarFn,
        weight: float = 1.0,
        *,
        hessian: HessFn | None = None,
    ) -> Cost:
        """Add ``weight · fn(*blocks)`` to the objective (``hessian``: see :meth:`constrain`)."""
        cost = Cost(name, tuple(blocks), fn, float(weight), hessian)
        self.costs.append(cost)
        return cost

    # -- vectors --------------------------------------------------------------------------
    @property
    def n(self) -> int:
        """Number of decision variables."""
        return self._n

    @property
    def m(self) -> int:
        """Number of constraint rows."""
        return sum(c.size for c in self.constraints)

    @property
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Variable bounds ``(lower, upper)``, shape ``(n,)`` each."""
        return np.concatenate(self._lower), np.concatenate(self._upper)

    @property
    def guess(self) -> np.ndarray:
        """The initial guess, shape ``(n,)``."""
        return np.concatenate(self._guess)

    def _block(self, var: Var | str) -> tuple[Var, int]:
        """A block and its position among the blocks (unknown names refused)."""
        if isinstance(var, str):
            if var not in self.variables:
                raise UnknownName("variable", var, list(self.variables))
            var = self.variables[var]
        if len(self._order) != len(self.variables):
            self._order = {name: k for k, name in enumerate(self.variables)}
        return var, self._order[var.name]

    @staticmethod
    def _shaped(var: Var, value: float | np.ndarray, what: str) -> np.ndarray:
        """``value`` broadcast to ``var``'s shape, flat (a wrong shape refused)."""
        arr = np.asarray(value, dtype=float)
        try:
            return np.broadcast_to(arr, var.shape).ravel().copy()
        except ValueError:
            raise InvalidInput(
                what, f"variable {var.name!r} has shape {var.shape}, got shape {arr.shape}"
            ) from None

    def set_guess(self, var: Var | str, value: float | np.ndarray) -> None:
        """Replace a block's initial guess (clipped to its bounds)."""
        var, k = self._block(var)
        self._guess[k] = np.clip(self._shaped(var, value, "guess"), self._lower[k], self._upper[k])

    def set_guesses(self, values: Mapping[str, np.ndarray]) -> None:
        """Guesses of the blocks named in ``values`` (a solution's ``values``).

        A warm start of a problem that has more or fewer blocks than the one solved.
        """
        for name, value in values.items():
            if name in self.variables:
                self.set_guess(name, value)

    def set_bounds(self, var: Var | str, lower: float | np.ndarray, upper: float | np.ndarray):
        """Replace a block's bounds (fix a block with ``lower == upper``)."""
        var, k = self._block(var)
        self._lower[k] = self._shaped(var, lower, "bounds")
        self._upper[k] = self._shaped(var, upper, "bounds")
        self._guess[k] = np.clip(self._guess[k], self._lower[k], self._upper[k])

    def value(self, x: np.ndarray, var: Var | str) -> np.ndarray:
        """A block's value in the decision vector ``x``, in its shape."""
        var = self.variables[var] if isinstance(var, str) else var
        return x[var.index].reshape(var.shape)

    def unpack(self, x: np.ndarray) -> dict[str, np.ndarray]:
        """Every block's value, by name."""
        return {name: self.value(x, v) for name, v in self.variables.items()}

    # -- evaluation -----------------------------------------------------------------------
    def _args(self, x: np.ndarray, blocks: Sequence[Var]) -> list[np.ndarray]:
        return [x[b.index].reshape(b.shape) for b in blocks]

    def objective(self, x: np.ndarray) -> float:
        """The objective ``Σ weight · cost``."""
        return float(sum(c.weight * c.fn(*self._args(x, c.blocks))[0] for c in self.costs))

    def gradient(self, x: np.ndarray) -> np.ndarray:
        """The objective's gradient, shape ``(n,)``."""
        g = np.zeros(self.n)
        for c in self.costs:
            _, grads = c.fn(*self._args(x, c.blocks))
            for b, gb in zip(c.blocks, grads, strict=True):
                g[b.index] += c.weight * np.ravel(gb)
        return g

    def constraint_values(self, x: np.ndarray) -> np.ndarray:
        """All constraint rows stacked, shape ``(m,)``."""
        if not self.constraints:
            return np.zeros(0)
        return np.concatenate(
            [np.ravel(c.fn(*self._args(x, c.blocks))[0]) for c in self.constraints]
        )

    def constraints_and_jacobian(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`constraint_values` and :meth:`jacobian_values` from one pass over the terms.

        A term computes its rows and their Jacobian together; IPOPT asks for the Jacobian at
        the point whose rows it asked for last, so the solver keeps both.
        """
        if not self.constraints:
            return np.zeros(0), np.zeros(0)
        vals, out = [], []
        for c in self.constraints:
            val, jacs = c.fn(*self._args(x, c.blocks))
            vals.append(np.ravel(val))
            for b, jb in zip(c.blocks, jacs, strict=True):
                out.append(_entries(jb, c.size, b.size))
        return np.concatenate(vals), np.concatenate(out) if out else np.zeros(0)

    def structure(self) -> tuple[np.ndarray, np.ndarray]:
        """Row and column indices of the Jacobian's nonzero blocks (dense per block)."""
        rows, cols = [], []
        r0 = 0
        for c in self.constraints:
            r = np.arange(r0, r0 + c.size)
            for b in c.blocks:
                rr, cc = np.meshgrid(r, b.index, indexing="ij")
                rows.append(rr.ravel())
                cols.append(cc.ravel())
            r0 += c.size
        if not rows:
            return np.zeros(0, dtype=int), np.zeros(0, dtype=int)
        return np.concatenate(rows), np.concatenate(cols)

    def jacobian_values(self, x: np.ndarray) -> np.ndarray:
        """The Jacobian's entries in the order of :meth:`structure`."""
        return self.constraints_and_jacobian(x)[1]

    def jacobian(self, x: np.ndarray) -> np.ndarray:
        """The constraint Jacobian as a dense ``(m, n)`` array (for tests and small problems)."""
        rows, cols = self.structure()
        jac = np.zeros((self.m, self.n))
        np.add.at(jac, (rows, cols), self.jacobian_values(x))
        return jac

    # -- second derivatives -----------------------------------------------------------------
    def _hessian_layout(self) -> tuple[np.ndarray, np.ndarray, list[tuple]]:
        """Per term: its variable indices, its nonlinear ones, its Hessian entries.

        The entries are where its lower-triangle entries go in the sparse Hessian.
        """
        terms = []
        keys = []
        every: list[Constraint | Cost] = [*self.constraints, *self.costs]
        for term in every:
            idx = (
                np.concatenate([b.index for b in term.blocks])
                if term.blocks
                else np.zeros(0, dtype=int)
            )
            if isinstance(term, Constraint):
                nl = (
                    np.concatenate(
                        [
                            np.ones(b.size, bool) if i in term.nonlinear else np.zeros(b.size, bool)
                            for i, b in enumerate(term.blocks)
                        ]
                    )
                    if term.blocks
                    else np.zeros(0, bool)
                )
            else:
                nl = np.ones(len(idx), bool)
            cols = np.flatnonzero(nl)
            # pairs (local i, local j in nonlinear columns) with global row >= global col
            li, lj = np.meshgrid(np.arange(len(idx)), cols, indexing="ij")
            gi, gj = idx[li], idx[lj]
            row, col = np.maximum(gi, gj), np.minimum(gi, gj)
            key = row * self.n + col
            # a pair of two nonlinear columns appears twice; keep one
            both = nl[li] & (li < lj)
            keep = ~both
            terms.append((term, idx, cols, li[keep], lj[keep], key[keep]))
            keys.append(key[keep])
        allkeys = np.unique(np.concatenate(keys)) if keys else np.zeros(0, dtype=int)
        row0, r0 = {}, 0
        for c in self.constraints:
            row0[id(c)] = r0
            r0 += c.size
        layout = []
        for t, idx, cols, li, lj, k in terms:
            ends = np.cumsum([b.size for b in t.blocks])
            spans = tuple(
                (int(e - b.size), int(e), b.shape) for b, e in zip(t.blocks, ends, strict=True)
            )
            rows: slice | None = None
            shapes: tuple[tuple[int, int], ...] = ()
            if isinstance(t, Constraint):
                rows = slice(row0[id(t)], row0[id(t)] + t.size)
                shapes = tuple((t.size, b.size) for b in t.blocks)
            colpos = np.searchsorted(cols, lj)  # lj's position among the differenced columns
            plan = _TermPlan(spans, len(np.unique(idx)) == len(idx), rows, shapes, colpos)
            layout.append((t, idx, cols, li, lj, np.searchsorted(allkeys, k), plan))
        return allkeys // self.n, allkeys % self.n, layout

    def hessian_structure(self) -> tuple[np.ndarray, np.ndarray]:
        """Row and column indices of the Lagrangian Hessian's lower triangle."""
        rows, cols, self._layout = self._hessian_layout()
        return rows, cols

    def hessian_values(
        self, x: np.ndarray, multipliers: np.ndarray, obj_factor: float, step: float = 1e-7
    ) -> np.ndarray:
        """``obj_factor ∇²f + Σ λ_i ∇²c_i`` at the entries of :meth:`hessian_structure`.

        A term's exact Hessian where it gives one (``hessian=`` of :meth:`constrain` and
        :meth:`minimize`); otherwise forward differences of its exact first derivatives over
        its nonlinear variables only (a few per term: cheap, and accurate to about ``step``
        relative, which is all a Newton step needs).
        """
        if not hasattr(self, "_layout"):
            self.hessian_structure()
        out = np.zeros(int(max((ly[5].max(initial=-1) for ly in self._layout), default=-1)) + 1)
        for term, idx, cols, li, lj, pos, plan in self._layout:
            if not len(cols):
                continue
            xs = x[idx].copy()
            spans, distinct, rows = plan.spans, plan.distinct, plan.rows
            w = multipliers[rows] if rows is not None else obj_factor * term.weight
            if term.hessian is not None and distinct:  # exact second derivatives
                h = term.hessian(w, *[xs[a:b].reshape(shape) for a, b, shape in spans])
                np.add.at(out, pos, h[li, lj])
                continue

            def local_grad(z, term=term, idx=idx, plan=plan, w=w):
                spans, distinct, rows, shapes = plan.spans, plan.distinct, plan.rows, plan.shapes
                if distinct:  # the blocks' values straight from z (views, no copy of x)
                    args = [z[a:b].reshape(shape) for a, b, shape in spans]
                else:  # a block given twice: both copies move together
                    xx = x.copy()
                    xx[idx] = z
                    args = self._args(xx, term.blocks)
                if rows is not None:
                    _, jacs = term.fn(*args)
                    # λᵀ J block by block (a block's Jacobian may be a broadcastable scalar)
                    return np.concatenate(
                        [
                            w @ j
                            if type(j) is np.ndarray and j.shape == shape
                            else w @ np.broadcast_to(np.asarray(j, float), shape)
                            for shape, j in zip(shapes, jacs, strict=True)
                        ]
                    )
                _, grads = term.fn(*args)
                return w * np.concatenate([np.ravel(g) for g in grads])

            base = local_grad(xs)
            h_cols = np.empty((len(idx), len(cols)))
            for k, j in enumerate(cols):
                hj = step * max(1.0, abs(xs[j]))
                z = xs.copy()
                z[j] += hj
                h_cols[:, k] = (local_grad(z) - base) / hj
            np.add.at(out, pos, h_cols[li, plan.colpos])
        return out

    def violation(self, x: np.ndarray) -> float:
        """Largest violation of a constraint row or a variable bound."""
        g = self.constraint_values(x)
        lo, hi = (
            (
                np.concatenate([c.lower for c in self.constraints]),
                np.concatenate([c.upper for c in self.constraints]),
            )
            if self.constraints
            else (np.zeros(0), np.zeros(0))
        )
        xl, xu = self.bounds
        parts = [
            np.maximum(lo - g, 0),
            np.maximum(g - hi, 0),
            np.maximum(xl - x, 0),
            np.maximum(x - xu, 0),
        ]
        return float(max((np.max(p) for p in parts if p.size), default=0.0))


@dataclass(frozen=True)
class Solution:
    """What IPOPT returned.

    Attributes:
        x: The decision vector.
        values: Every block's value, by name.
        objective: The objective at ``x``.
        status: IPOPT's status (0 solved, 1 solved to the acceptable level, ...).
        message: IPOPT's message.
        iterations: IPOPT iterations.
        wall_time: Wall time of the solve [s].
        violation: Largest constraint or bound violation at ``x``.
        multipliers: ``(λ_g, z_L, z_U)``: IPOPT's constraint and bound multipliers at ``x``
            (a warm start of a nearby problem reuses them).
        hessian: The Hessian of the solve that gave ``x``: ``"exact"`` (Newton steps on the
            Lagrangian's Hessian) or ``"limited-memory"`` (IPOPT's L-BFGS).
        stages: Each IPOPT run of the solve, ``(hessian, iterations, wall time [s],
            converged)``: one, or with ``hessian_approximation="auto"`` the quasi-Newton
            run and, if it did not converge, the exact one after it; ``iterations`` and
            ``wall_time`` are their sums.
    """

    x: np.ndarray
    values: dict[str, np.ndarray]
    objective: float
    status: int
    message: str
    iterations: int
    wall_time: float
    violation: float
    multipliers: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
    hessian: str = "exact"
    stages: tuple[tuple[str, int, float, bool], ...] = ()

    @property
    def method(self) -> str:
        """How IPOPT's steps were made, for a report.

        ``"L-BFGS"``, ``"exact Hessian"``, or ``"exact Hessian after 500 L-BFGS iterations"``
        (``"auto"``'s fallback).
        """
        names = {"limited-memory": "L-BFGS", "exact": "exact Hessian"}
        runs = self.stages or ((self.hessian, self.iterations, self.wall_time, self.success),)
        out = names.get(runs[-1][0], runs[-1][0])
        for hessian, iterations, _, _ in runs[:-1]:
            out += f" after {iterations} {names.get(hessian, hessian)} iterations"
        return out

    @property
    def success(self) -> bool:
        """Whether IPOPT converged (status 0 or 1)."""
        return self.status in CONVERGED


#: IPOPT options pinleg sets unless the caller overrides them. ``hessian_approximation``
#: takes IPOPT's ``"exact"`` and ``"limited-memory"``, and pinleg's ``"auto"`` (see
#: :func:`solve`).
DEFAULT_OPTIONS: dict[str, object] = {
    "hessian_approximation": "exact",
    "tol": 1e-6,
    "constr_viol_tol": 1e-9,
    "max_iter": 3000,
    "print_level": 0,
    "sb": "yes",
    "mu_strategy": "adaptive",
}


#: IPOPT options of a warm start from a solution's primal and dual point: start close to
#: the boundary it converged at, with a small barrier parameter.
WARM_START_OPTIONS: dict[str, object] = {
    "warm_start_init_point": "yes",
    "warm_start_bound_push": 1e-9,
    "warm_start_slack_bound_push": 1e-9,
    "warm_start_mult_bound_push": 1e-9,
    "mu_init": 1e-6,
}


#: IPOPT options of a start from a close primal guess (a nearby problem's solution carried
#: over without its multipliers, e.g. a reduced model's optimum): a small barrier parameter,
#: and the guess not pushed off the bounds it is at. From the default barrier (0.1) such a
#: start first moves far from the guess and can take hundreds of iterations to come back.
CLOSE_GUESS_OPTIONS: dict[str, object] = {
    "mu_init": 1e-6,
    "bound_push": 1e-9,
    "bound_frac": 1e-9,
    "slack_bound_push": 1e-9,
    "slack_bound_frac": 1e-9,
}


def _entries(jac: object, rows: int, cols: int) -> np.ndarray:
    """A block's Jacobian entries row by row; a term may give a broadcastable scalar or row."""
    if type(jac) is np.ndarray and jac.shape == (rows, cols) and jac.dtype == np.float64:
        return jac.ravel()  # the common case, without broadcast_to's cost (16 ms a pass)
    return np.broadcast_to(np.asarray(jac, dtype=float), (rows, cols)).ravel()


class _Callbacks:
    """IPOPT's view of a :class:`Problem` (cyipopt's ``problem_obj``); counts iterations."""

    def __init__(self, problem: Problem) -> None:
        self.problem = problem
        self.structure = problem.structure()
        self.hessian_pattern = problem.hessian_structure()
        self.iterations = 0
        # the Jacobian computed with the last rows asked for, and their point
        self._jacobian_at: tuple[np.ndarray, np.ndarray] | None = None

    def objective(self, x: np.ndarray) -> float:
        return self.problem.objective(x)

    def gradient(self, x: np.ndarray) -> np.ndarray:
        return self.problem.gradient(x)

    def constraints(self, x: np.ndarray) -> np.ndarray:
        rows, jac = self.problem.constraints_and_jacobian(x)
        self._jacobian_at = (x.copy(), jac)
        return rows

    def jacobian(self, x: np.ndarray) -> np.ndarray:
        kept = self._jacobian_at
        if kept is not None and np.array_equal(kept[0], x):
            return kept[1]
        return self.problem.jacobian_values(x)

    def jacobianstructure(self) -> tuple[np.ndarray, np.ndarray]:
        return self.structure

    def hessianstructure(self) -> tuple[np.ndarray, np.ndarray]:
        return self.hessian_pattern

    def hessian(self, x: np.ndarray, lagrange: np.ndarray, obj_factor: float) -> np.ndarray:
        return self.problem.hessian_values(x, lagrange, obj_factor)

    def intermediate(self, alg_mod: int, iter_count: int, *args: object) -> None:
        self.iterations = int(iter_count)


def _start(
    problem: Problem,
    guess: np.ndarray | None,
    options: Mapping[str, object] | None,
    warm: Solution | None,
) -> tuple[np.ndarray, Mapping[str, object] | None]:
    """The start point and the options of a solve (a warm start's own options first)."""
    if warm is not None:
        if (
            warm.multipliers is None
            or warm.x.shape != (problem.n,)
            or len(warm.multipliers[0]) != problem.m
        ):
            raise InvalidInput(
                "warm",
                f"a solution of a problem with {problem.n} variables "
                f"and {problem.m} constraint rows, with multipliers",
            )
        guess = warm.x
        options = {**WARM_START_OPTIONS, **(options or {})}
    x0 = problem.guess if guess is None else np.asarray(guess, dtype=float).copy()
    if x0.shape != (problem.n,):
        raise InvalidInput("guess", f"expected shape ({problem.n},), got {x0.shape}")
    return x0, options


#: ``hessian_approximation="auto"``: the quasi-Newton run's iteration cap before the exact
#: Hessian takes over.
QUASI_NEWTON_ITERATIONS = 500

#: The values of ``hessian_approximation`` :func:`solve` takes.
HESSIAN_APPROXIMATIONS = ("exact", "limited-memory", "auto")


@keyword_only
def solve(
    problem: Problem,
    *,
    guess: np.ndarray | None = None,
    options: Mapping[str, object] | None = None,
    warm: Solution | None = None,
) -> Solution:
    """Solve the problem with IPOPT.

    The option ``hessian_approximation`` chooses the Newton steps' Hessian: ``"exact"`` (the
    default: the terms' second derivatives, exact or by differences of their exact
    gradients; few iterations, each costly), IPOPT's ``"limited-memory"`` (L-BFGS: no
    Hessian evaluated, cheap iterations, sometimes many more or no convergence), or
    pinleg's ``"auto"``: L-BFGS for at most :data:`QUASI_NEWTON_ITERATIONS` iterations, and
    if it stops without converging, the exact Hessian from the same start (the result is
    then the exact solve's; :attr:`Solution.stages` lists both runs). Measured on the three-link
    report's zero-dynamics designs: the same optima in a tenth of the time.

    Args:
        problem: The program.
        guess: Initial decision vector (a previous solution's ``x``: a primal warm start);
            default the blocks' guesses.
        options: IPOPT options over :data:`DEFAULT_OPTIONS` and ``problem.options``.
        warm: A solution of a problem of the same layout (the same blocks and rows, other
            data): start from its ``x`` and multipliers with :data:`WARM_START_OPTIONS`.

    Raises:
        MissingDependency: ``cyipopt`` is not installed.
        InvalidInput: A ``hessian_approximation`` other than
            :data:`HESSIAN_APPROXIMATIONS`, a guess or warm start of another layout.
        OptimizationFailed: IPOPT stopped without converging; ``error.solution`` holds the
            last iterate.
    """
    hessian = {**DEFAULT_OPTIONS, **problem.options, **(options or {})}["hessian_approximation"]
    if hessian not in HESSIAN_APPROXIMATIONS:
        raise InvalidInput(
            "hessian_approximation", f"one of {HESSIAN_APPROXIMATIONS}, got {hessian!r}"
        )
    if hessian != "auto":
        return _solve_once(problem, guess, options, warm, {})
    try:
        return _solve_once(
            problem,
            guess,
            options,
            warm,
            {"hessian_approximation": "limited-memory", "max_iter": QUASI_NEWTON_ITERATIONS},
        )
    except OptimizationFailed as exc:
        first = exc.solution
        assert isinstance(first, Solution)
    try:
        sol = _solve_once(problem, guess, options, warm, {"hessian_approximation": "exact"})
    except OptimizationFailed as exc:
        last = exc.solution
        assert isinstance(last, Solution)
        raise OptimizationFailed(
            last.status, last.message, last.iterations, last.violation, _after(first, last)
        ) from exc
    return _after(first, sol)


def _after(first: Solution, second: Solution) -> Solution:
    """``second``, its iterations, time and stages counting ``first``'s run before it."""
    return dataclasses.replace(
        second,
        iterations=first.iterations + second.iterations,
        wall_time=first.wall_time + second.wall_time,
        stages=first.stages + second.stages,
    )


def _solve_once(
    problem: Problem,
    guess: np.ndarray | None,
    options: Mapping[str, object] | None,
    warm: Solution | None,
    forced: Mapping[str, object],
) -> Solution:
    """One IPOPT run.

    Its options: :data:`DEFAULT_OPTIONS`, the problem's, a warm start's, the call's, then
    ``forced`` (``"auto"``'s stage: its Hessian and iteration cap).
    """
    try:
        import cyipopt  # noqa: PLC0415 (an optional, heavy dependency)
    except ImportError as exc:  # pragma: no cover - the package depends on it
        raise MissingDependency("cyipopt-wheels", "trajectory optimization", "optimize") from exc
    x0, options = _start(problem, guess, options, warm)
    merged = {**DEFAULT_OPTIONS, **problem.options, **(options or {})}
    if "max_iter" in forced:  # a cap never raises the caller's own
        cap = min(cast(int, forced["max_iter"]), cast(int, merged["max_iter"]))
        forced = {**forced, "max_iter": cap}
    merged = {**merged, **forced}
    callbacks = _Callbacks(problem)
    xl, xu = problem.bounds
    empty = np.zeros(0)
    cl = np.concatenate([c.lower for c in problem.constraints]) if problem.constraints else empty
    cu = np.concatenate([c.upper for c in problem.constraints]) if problem.constraints else empty
    nlp = cyipopt.Problem(
        n=problem.n, m=problem.m, problem_obj=callbacks, lb=xl, ub=xu, cl=cl, cu=cu
    )
    for key, val in merged.items():
        nlp.add_option(key, val)
    start = time.perf_counter()
    if warm is not None and warm.multipliers is not None:
        x, info = nlp.solve(np.clip(x0, xl, xu), *warm.multipliers)
    else:
        x, info = nlp.solve(np.clip(x0, xl, xu))
    wall = time.perf_counter() - start
    msg = info["status_msg"]
    status, hessian = int(info["status"]), str(merged["hessian_approximation"])
    sol = Solution(
        x=x,
        values=problem.unpack(x),
        objective=float(info["obj_val"]),
        status=status,
        message=msg.decode() if isinstance(msg, bytes) else str(msg),
        iterations=callbacks.iterations,
        wall_time=wall,
        violation=problem.violation(x),
        multipliers=(
            np.asarray(info["mult_g"]),
            np.asarray(info["mult_x_L"]),
            np.asarray(info["mult_x_U"]),
        ),
        hessian=hessian,
        stages=((hessian, callbacks.iterations, wall, status in CONVERGED),),
    )
    if not sol.success:
        raise OptimizationFailed(sol.status, sol.message, sol.iterations, sol.violation, sol)
    return sol


@keyword_only
def sweep(
    build: Callable[[float], Problem],
    values: Sequence[float],
    *,
    options: Mapping[str, object] | None = None,
) -> list[Solution]:
    """Solve a family of problems along a parameter, each from the previous solution.

    ``build(value)`` must give problems of one layout (the same blocks and rows: a speed, a
    step length or a friction coefficient changes, the transcription does not). The first
    is solved from its own guess; each next one warm-starts from its neighbour's primal and
    dual point, and if that fails, once more from its neighbour's ``x`` alone.

    Raises:
        OptimizationFailed: A problem of the sweep did not converge; the message names its
            value, and ``error.solution`` is its last iterate.
    """
    out: list[Solution] = []
    for value in values:
        problem = build(value)
        try:
            if not out:
                out.append(solve(problem, options=options))
                continue
            try:
                out.append(solve(problem, options=options, warm=out[-1]))
            except OptimizationFailed:
                out.append(solve(problem, guess=out[-1].x, options=options))
        except OptimizationFailed as exc:
            sol = exc.solution
            assert isinstance(sol, Solution)
            raise OptimizationFailed(
                sol.status,
                f"{sol.message} (at the sweep's value {value!r}, after {len(out)} solved)",
                sol.iterations,
                sol.violation,
                sol,
            ) from exc
    return out


@dataclass(frozen=True)
class DerivativeCheck:
    """The analytical derivatives against central differences.

    Attributes:
        jacobian_error: Largest ``|J − J_fd|`` over the constraint Jacobian.
        gradient_error: Largest ``|∇f − ∇f_fd|``.
        worst: Name of the constraint (or cost) with the largest error.
        scale: Largest ``|J|`` entry, for a relative reading.
        hessian_error: With ``hessian=True``: largest ``|H − H_fd|`` of the Lagrangian's
            Hessian (:meth:`Problem.hessian_values`, at random multipliers) against central
            differences of its exact gradient, relative to ``max(1, max|H_fd|)``; it catches a
            wrong ``linear=`` declaration. NaN when not checked.
    """

    jacobian_error: float
    gradient_error: float
    worst: str
    scale: float
    hessian_error: float = float("nan")


def _hessian_error(problem: Problem, x: np.ndarray, step: float, seed: int = 0) -> float:
    """:meth:`Problem.hessian_values` against central differences of the exact gradient."""
    lam = np.random.default_rng(seed).standard_normal(problem.m)
    rows, cols = problem.hessian_structure()
    dense = np.zeros((problem.n, problem.n))
    np.add.at(dense, (rows, cols), problem.hessian_values(x, lam, 1.0))
    dense = np.tril(dense) + np.tril(dense, -1).T

    def grad(z: np.ndarray) -> np.ndarray:
        return problem.gradient(z) + problem.jacobian(z).T @ lam

    fd = np.zeros_like(dense)
    for i in range(problem.n):
        e = np.zeros(problem.n)
        e[i] = step
        fd[:, i] = (grad(x + e) - grad(x - e)) / (2 * step)
    fd = 0.5 * (fd + fd.T)
    return float(np.abs(dense - fd).max() / max(1.0, np.abs(fd).max()))


@keyword_only
def check_derivatives(
    problem: Problem, x: np.ndarray, *, step: float = 1e-6, hessian: bool = False
) -> DerivativeCheck:
    """Compare every analytical derivative with central differences at ``x``.

    ``hessian``: also the Lagrangian's Hessian (``n`` Jacobian evaluations more).
    """
    x = np.asarray(x, dtype=float)
    jac = problem.jacobian(x)
    grad = problem.gradient(x)
    jac_fd = np.zeros_like(jac)
    grad_fd = np.zeros(problem.n)
    for i in range(problem.n):
        e = np.zeros(problem.n)
        e[i] = step
        jac_fd[:, i] = (problem.constraint_values(x + e) - problem.constraint_values(x - e)) / (
            2 * step
        )
        grad_fd[i] = (problem.objective(x + e) - problem.objective(x - e)) / (2 * step)
    err = np.abs(jac - jac_fd)
    names = [c.name for c in problem.constraints for _ in range(c.size)]
    worst = names[int(np.argmax(err.max(axis=1)))] if err.size else ""
    gerr = float(np.max(np.abs(grad - grad_fd))) if problem.n else 0.0
    jerr = float(err.max()) if err.size else 0.0
    if gerr > jerr and problem.costs:
        worst = "objective"
    return DerivativeCheck(
        jerr,
        gerr,
        worst,
        float(np.abs(jac).max()) if jac.size else 0.0,
        _hessian_error(problem, x, step) if hessian else float("nan"),
    )
