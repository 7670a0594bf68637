"""Configurations on Pinocchio's Lie groups as NLP variables: a chart for the transcription.

A free-flyer or spherical joint's orientation is a unit quaternion ``(x, y, z, w)``, a planar
or unbounded revolute joint's angle a unit circle point ``(cos θ, sin θ)``: the configuration
``q`` has ``nq > nv`` coordinates, and Pinocchio's derivatives are in the tangent space
(``nv`` columns, the joint's local velocity). The transcription keeps the raw coordinates as
its variables, and

* every function of a configuration is evaluated at :meth:`Chart.normalize` ``(q)`` (each
  unit block divided by its norm), so it is a function of the raw coordinates everywhere,
  not only on the group;
* its raw-coordinate Jacobian is its tangent Jacobian times :meth:`Chart.tangent` ``(q)``,
  the ``(nv, nq)`` map from a raw change ``dq`` to the tangent step ``δ`` with
  ``normalize(q + dq) = normalize(q) ⊕ δ`` to first order (closed form per joint below; the
  radial direction of a unit block maps to zero, which is the normalization's derivative);
* a unit-norm row per block (:meth:`Chart.unit`) keeps the raw coordinates on the group, so
  the count of free variables is ``nv`` per sample;
* differences of configurations (the collocation defects, the joins) are
  ``pin.difference`` with ``pin.dDifference``'s Jacobians, chained the same way.

The tangent map per joint, at ``q̂ = normalize(q)`` with ``r`` the raw block's norm:

* free-flyer ``(p, quat)``: ``δ_lin = Rᵀ dp`` (its local linear velocity), ``δ_ω =
  2 vec(quat̂* ⊗ dquat) / r``, i.e. ``2 (w I − [u]×) du − 2 u dw`` over ``r`` for
  ``quat̂ = (u, w)``;
* spherical: the quaternion's rows alone;
* planar ``(x, y, c, s)``: ``δ_lin = R₂ᵀ (dx, dy)``, ``δ_θ = (c ds − s dc) / r²``;
* unbounded revolute ``(c, s)``: ``δ_θ = (c ds − s dc) / r²`` (the change of ``atan2(s, c)``);
* every other joint is flat: the identity.

Everything here is checked against central differences of ``f(normalize(q))`` in the tests.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from pinleg.exceptions import UnsupportedModel


@dataclass(frozen=True)
class _Block:
    """One joint's coordinates: its kind, where its ``q`` and ``v`` start, their sizes."""

    kind: str  # "flat", "free-flyer", "spherical", "planar", "circle"
    iq: int
    iv: int
    nq: int
    nv: int


def _kind(jm: pin.JointModel) -> str:
    name = jm.shortname()
    if "FreeFlyer" in name:
        return "free-flyer"
    if name == "JointModelSpherical":
        return "spherical"
    if name == "JointModelPlanar":
        return "planar"
    if "RevoluteUnbounded" in name or name.startswith("JointModelRUB"):
        return "circle"
    if "Composite" in name:
        return "composite"
    if jm.nq != jm.nv:
        return "unknown"
    return "flat"


class Chart:
    """The raw-coordinate chart of a model's configuration space (see the module).

    Args:
        model: The Pinocchio model.
        name: The mechanism's name, for messages.

    Raises:
        UnsupportedModel: A composite joint, or a joint whose ``nq ≠ nv`` is none of the kinds
            above.
    """

    def __init__(self, model: pin.Model, name: str = "model"):
        self.model = model
        self.nq, self.nv = model.nq, model.nv
        self.blocks: list[_Block] = []
        for j in range(1, model.njoints):
            jm = model.joints[j]
            if jm.nq == 0:  # a mimic joint: no coordinate of its own
                continue
            kind = _kind(jm)
            if kind in ("composite", "unknown"):
                raise UnsupportedModel(
                    name,
                    "the optimization layer",
                    f"joint {model.names[j]!r} is a {jm.shortname()} (nq = {jm.nq}, nv = {jm.nv})",
                )
            self.blocks.append(_Block(kind, jm.idx_q, jm.idx_v, jm.nq, jm.nv))
        #: Whether the coordinates are flat (``nq == nv``, every tangent map the identity).
        self.flat = all(b.kind == "flat" for b in self.blocks)
        # the unit blocks: (start in q, length 4 or 2)
        units = []
        for b in self.blocks:
            if b.kind in ("free-flyer", "spherical"):
                units.append((b.iq + (3 if b.kind == "free-flyer" else 0), 4))
            elif b.kind in ("planar", "circle"):
                units.append((b.iq + (2 if b.kind == "planar" else 0), 2))
        self.units: list[tuple[int, int]] = units
        flat = [b for b in self.blocks if b.kind == "flat"]
        self._flat_q = np.array([b.iq + k for b in flat for k in range(b.nq)], dtype=int)
        self._flat_v = np.array([b.iv + k for b in flat for k in range(b.nv)], dtype=int)

    # -- values -----------------------------------------------------------------------------
    def normalize(self, q: np.ndarray) -> np.ndarray:
        """``q`` with each unit block divided by its norm (a copy; flat models: ``q`` itself)."""
        if self.flat:
            return q
        out = np.array(q, dtype=float)
        for start, n in self.units:
            out[start : start + n] /= np.linalg.norm(out[start : start + n])
        return out

    def unit(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The unit-norm rows ``|block|² − 1`` and their Jacobian ``(n_units, nq)``."""
        val = np.empty(len(self.units))
        jac = np.zeros((len(self.units), self.nq))
        for k, (start, n) in enumerate(self.units):
            x = q[start : start + n]
            val[k] = x @ x - 1.0
            jac[k, start : start + n] = 2.0 * x
        return val, jac

    # -- derivatives ------------------------------------------------------------------------
    def tangent(self, q: np.ndarray) -> np.ndarray:
        """``∂δ/∂q``: the ``(nv, nq)`` map of a raw change to its tangent step (module doc)."""
        out = np.zeros((self.nv, self.nq))
        out[self._flat_v, self._flat_q] = 1.0
        for b in self.blocks:
            if b.kind == "flat":
                continue
            iq, iv = b.iq, b.iv
            if b.kind in ("free-flyer", "spherical"):
                jq = iq + 3 if b.kind == "free-flyer" else iq
                jv = iv + 3 if b.kind == "free-flyer" else iv
                x = q[jq : jq + 4]
                r = np.linalg.norm(x)
                u, w = x[:3] / r, x[3] / r
                skew = np.array([[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]])
                out[jv : jv + 3, jq : jq + 3] = 2.0 * (w * np.eye(3) - skew) / r
                out[jv : jv + 3, jq + 3] = -2.0 * u / r
                if b.kind == "free-flyer":
                    rot = pin.Quaternion(x[3], x[0], x[1], x[2]).normalized().matrix()
                    out[iv : iv + 3, iq : iq + 3] = rot.T
            else:  # planar (x, y, c, s) or circle (c, s)
                jq = iq + 2 if b.kind == "planar" else iq
                jv = iv + 2 if b.kind == "planar" else iv
                c, s = q[jq], q[jq + 1]
                r2 = c * c + s * s
                out[jv, jq] = -s / r2
                out[jv, jq + 1] = c / r2
                if b.kind == "planar":
                    cn, sn = c / np.sqrt(r2), s / np.sqrt(r2)
                    out[iv : iv + 2, iq : iq + 2] = np.array([[cn, sn], [-sn, cn]])
        return out

    def chain(self, q: np.ndarray, jac: np.ndarray) -> np.ndarray:
        """A tangent Jacobian ``(m, nv)`` at ``normalize(q)`` as the raw one ``(m, nq)``."""
        if self.flat:
            return jac
        return jac @ self.tangent(q)

    def difference(
        self, q0: np.ndarray, q1: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(q̂₁ ⊖ q̂₀, ∂/∂q₀, ∂/∂q₁)``: ``pin.difference`` and its raw Jacobians ``(nv, nq)``."""
        a, b = self.normalize(q0), self.normalize(q1)
        d = pin.difference(self.model, a, b)
        d0 = pin.dDifference(self.model, a, b, pin.ARG0)
        d1 = pin.dDifference(self.model, a, b, pin.ARG1)
        return d, d0 @ self.tangent(q0), d1 @ self.tangent(q1)

    def world_difference(
        self, q0: np.ndarray, q1: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`difference` with each free-flyer's linear rows the world ``p₁ − p₀``.

        What a join compares: a gait that moves on frees the base's world ``x`` (and ``y``),
        not its local linear velocity's direction. The angular rows stay the rotation's
        ``log₃(R₀ᵀ R₁)`` (the angular part of ``log₆`` is that of the rotation).
        """
        d, d0, d1 = self.difference(q0, q1)
        for blk in self.blocks:
            if blk.kind != "free-flyer":
                continue
            rows, cols = slice(blk.iv, blk.iv + 3), slice(blk.iq, blk.iq + 3)
            d[rows] = q1[cols] - q0[cols]
            d0[rows] = 0.0
            d1[rows] = 0.0
            d0[rows, cols] = -np.eye(3)
            d1[rows, cols] = np.eye(3)
        return d, d0, d1

    def translation_index(self, joint: int, axis: int) -> tuple[int, int]:
        """``(q index, v index)`` of a free-flyer's world translation ``axis`` (0, 1, 2).

        The ``q`` index is the world coordinate; the ``v`` index is that of the row
        :meth:`world_difference` gives it.
        """
        jm = self.model.joints[joint]
        return int(jm.idx_q + axis), int(jm.idx_v + axis)
