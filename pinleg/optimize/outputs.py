"""Virtual constraints held by a full-order collocation: the HZD gait without the reduction.

:class:`~pinleg.optimize.hzd.ZeroDynamicsGait` designs a gait in the two-dimensional zero
dynamics. :class:`VirtualConstraints` states the same design problem on a
:class:`~pinleg.optimize.collocation.Transcription` of the floating walker, where the
equations of motion, the held stance foot and the impact are the full ones: the outputs

    y = q_out − h_d(s),   s = (θ − θ⁺)/(θ⁻ − θ⁺),   h_d(s) = Σ α_k b_k(s)   (Bezier, degree M)

are zero at every sample, with ``α``, ``θ⁺``, ``θ⁻`` decision variables. The step starts at
``θ = θ⁺`` and ends at ``θ = θ⁻``; at the first node (just after the relabelled impact) also
``ẏ = 0`` (impact invariance: the post-impact state is on the surface) and ``ÿ = 0`` (the
state leaves it along the surface). That count is square: per interval the torques are
fixed by ``y = 0`` at the next node (and, under Hermite–Simpson, at the midpoint, where the
outputs are held too), and at the first node by ``ÿ = 0``; ``ẏ`` and ``ÿ`` at later
samples are zero up to the integration rule's error (``O(h²)`` trapezoidal, ``O(h⁴)``
Hermite–Simpson).

The two transcriptions discretize one continuous problem, so their optima agree to their
discretization errors: a check of the reduction (``κ₁``, ``κ₂``, the closed-form impact map)
against Pinocchio's full dynamics, and of either solver against the other.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from pinleg._api import keyword_only
from pinleg.control.zero_dynamics import ZeroDynamics
from pinleg.exceptions import InvalidInput, UnknownName
from pinleg.model.mechanism import Mechanism
from pinleg.numerics.bezier import bernstein
from pinleg.optimize.collocation import Transcription
from pinleg.optimize.derivatives import Point, Points, check_model, foot_point
from pinleg.optimize.hzd import clearance_profile
from pinleg.optimize.nlp import Problem, Var


class BezierOutputs:
    """The outputs ``y = q_out − h_d(s)``, ``s = (θ − θ⁺)/(θ⁻ − θ⁺)``, and their derivatives.

    Args:
        mech: The mechanism (flat coordinates).
        theta: The joint whose coordinate is ``θ``.
        outputs: The joints held on the curves.
        degree: Bezier degree ``M``.
    """

    @keyword_only
    def __init__(self, mech: Mechanism, theta: str, outputs: Sequence[str], *, degree: int = 5):
        if degree < 3:
            raise InvalidInput("virtual constraints", f"degree ≥ 3, got {degree}")
        check_model(mech, "virtual constraints")  # outputs are coordinates: flat ones
        self.mech, self.m = mech, int(degree)
        self.i_theta = _coordinate(mech, theta)
        self.out = np.array([_coordinate(mech, j) for j in outputs])
        self.n_o = len(self.out)

    def phase_of(self, q: np.ndarray, thp, thm) -> float:
        """``s`` of a configuration."""
        return float((q[self.i_theta] - thp[0]) / (thm[0] - thp[0]))

    def output(self, order: int, q, v, a, thp, thm, alpha):
        """``y``, ``ẏ`` or ``ÿ`` (``order`` 0, 1, 2) and its Jacobians.

        The Jacobians are w.r.t. ``(q, v, a, θ⁺, θ⁻, α)``.
        """
        nv, it, n_o = self.mech.nv, self.i_theta, self.n_o
        dlt = thm[0] - thp[0]
        s = (q[it] - thp[0]) / dlt
        b = bernstein(self.m, s, order + 1)  # (order + 2, M + 1)
        c = b @ alpha  # the curve's s-derivatives, (order + 2, n_o)
        w, wd = v[it], a[it]
        zero = np.zeros(n_o)
        own = [np.asarray(q), np.asarray(v), np.asarray(a)][order][self.out]
        if order == 0:
            val, d_s, d_dlt, d_w, d_wd = own - c[0], -c[1], zero, zero, zero
            d_alpha = -b[0]
        elif order == 1:
            val = own - c[1] * w / dlt
            d_s, d_dlt, d_w, d_wd = -c[2] * w / dlt, c[1] * w / dlt**2, -c[1] / dlt, zero
            d_alpha = -b[1] * w / dlt
        elif order == 2:
            val = own - c[2] * w**2 / dlt**2 - c[1] * wd / dlt
            d_s = -c[3] * w**2 / dlt**2 - c[2] * wd / dlt
            d_dlt = 2 * c[2] * w**2 / dlt**3 + c[1] * wd / dlt**2
            d_w, d_wd = -2 * c[2] * w / dlt**2, -c[1] / dlt
            d_alpha = -(b[2] * w**2 / dlt**2 + b[1] * wd / dlt)
        else:
            raise InvalidInput("order", f"0, 1 or 2, got {order}")
        sel = np.zeros((n_o, nv))
        sel[np.arange(n_o), self.out] = 1.0
        jq, jv, ja = np.zeros((n_o, nv)), np.zeros((n_o, nv)), np.zeros((n_o, nv))
        [jq, jv, ja][order][:] = sel
        jq[:, it] += d_s / dlt
        jv[:, it] += d_w
        ja[:, it] += d_wd
        jp = (d_s * (s - 1) / dlt - d_dlt)[:, None]
        jm = (-d_s * s / dlt + d_dlt)[:, None]
        return val, [jq, jv, ja, jp, jm, np.kron(d_alpha[None], np.eye(n_o))]


def _coordinate(mech: Mechanism, joint: str) -> int:
    model = mech.model
    if not model.existJointName(joint):
        raise UnknownName("joint", joint, list(model.names)[1:], mech.name)
    return int(model.joints[model.getJointId(joint)].idx_v)


def curve_parameters(
    problem: Problem, mech: Mechanism, name: str, curve: BezierOutputs
) -> tuple[Var, Var, Var]:
    """The blocks ``θ⁺``, ``θ⁻`` and ``α`` of a curve, bounded by the joint limits."""
    lo, hi = mech.model.lowerPositionLimit, mech.model.upperPositionLimit
    it, out = curve.i_theta, curve.out
    thp = problem.variable(f"{name}.theta_plus", 1, lo[it], hi[it])
    thm = problem.variable(f"{name}.theta_minus", 1, lo[it], hi[it])
    shape = (curve.m + 1, curve.n_o)
    alpha = problem.variable(
        f"{name}.alpha", shape, np.broadcast_to(lo[out], shape), np.broadcast_to(hi[out], shape)
    )
    return thp, thm, alpha


class VirtualConstraints:
    """Bezier virtual constraints ``q_out = h_d(s(θ))`` on one phase of a transcription.

    Args:
        t: The transcription (built, before solving).
        phase: The phase that walks on the constraints.
        theta: The joint whose coordinate is the phase variable ``θ`` (the stance leg's
            absolute angle for a walker on a base of prismatic joints).
        outputs: The joints held on the curves (the actuated ones).
        degree: Bezier degree ``M``.
        direction: ``-1`` if ``θ`` decreases along the step, ``+1`` otherwise.
        min_rate: ``direction · θ̇ ≥ min_rate`` at every node [rad/s].
    """

    @keyword_only
    def __init__(
        self,
        t: Transcription,
        phase: str,
        theta: str,
        outputs: Sequence[str],
        *,
        degree: int = 5,
        direction: int = -1,
        min_rate: float = 0.0,
    ):
        if phase not in t.vars:
            raise UnknownName("phase", phase, list(t.vars), t.mech.name)
        if direction not in (-1, 1):
            raise InvalidInput("virtual constraints", f"direction ±1, got {direction}")
        self.t, self.pv = t, t.vars[phase]
        self.curve = BezierOutputs(t.mech, theta, outputs, degree=degree)
        self.m, self.direction = self.curve.m, direction
        self.i_theta, self.out, self.n_o = self.curve.i_theta, self.curve.out, self.curve.n_o
        self.theta_plus, self.theta_minus, self.alpha = curve_parameters(
            t.problem, t.mech, phase, self.curve
        )
        self._build(min_rate)

    @property
    def parameters(self) -> list[Var]:
        """``θ⁺, θ⁻, α``: the curves' blocks."""
        return [self.theta_plus, self.theta_minus, self.alpha]

    def phase_of(self, q: np.ndarray, thp, thm) -> float:
        """``s`` of a configuration."""
        return self.curve.phase_of(q, thp, thm)

    def output(self, order: int, q, v, a, thp, thm, alpha):
        """``y``, ``ẏ`` or ``ÿ`` and its Jacobians (:meth:`BezierOutputs.output`)."""
        return self.curve.output(order, q, v, a, thp, thm, alpha)

    def _build(self, min_rate: float) -> None:
        prob, pv, it = self.t.problem, self.pv, self.i_theta
        par = self.parameters
        for k, q in enumerate(pv.q):

            def hold(q, thp, thm, alpha):
                val, j = self.output(0, q, q, q, thp, thm, alpha)
                return val, [j[0], *j[3:]]

            prob.constrain(f"{pv.label(k)}.outputs", [q, *par], self.n_o, hold)
        q0, v0, a0 = pv.q[0], pv.v[0], pv.a[0]

        def on_surface(q, v, thp, thm, alpha):
            val, j = self.output(1, q, v, v, thp, thm, alpha)
            return val, [j[0], j[1], *j[3:]]

        prob.constrain(f"{pv.phase.name}[0].outputs_rate", [q0, v0, *par], self.n_o, on_surface)

        def along_surface(q, v, a, thp, thm, alpha):
            return self.output(2, q, v, a, thp, thm, alpha)

        prob.constrain(
            f"{pv.phase.name}[0].outputs_acceleration",
            [q0, v0, a0, *par],
            self.n_o,
            along_surface,
            linear=(2,),
        )
        e = np.zeros(self.t.nv)
        e[it] = 1.0
        for name, q, var in (("start", q0, self.theta_plus), ("end", pv.q[-1], self.theta_minus)):
            prob.constrain(
                f"{pv.phase.name}.theta_{name}",
                [q, var],
                1,
                lambda q, th: (q[it : it + 1] - th, [e[None], -np.ones((1, 1))]),
                linear=(0, 1),
            )
        d = float(self.direction)
        prob.constrain(
            f"{pv.phase.name}.step_direction",
            [self.theta_plus, self.theta_minus],
            1,
            lambda p, m: (d * (m - p), [-d * np.ones((1, 1)), d * np.ones((1, 1))]),
            1e-3,
            np.inf,
            linear=(0, 1),
        )
        lower, upper = prob.bounds
        for v in pv.v:
            lo, hi = lower[v.index].copy(), upper[v.index].copy()
            if self.direction < 0:
                hi[it] = min(hi[it], -min_rate)
            else:
                lo[it] = max(lo[it], min_rate)
            prob.set_bounds(v, lo, hi)

    # -- constraints of the three-link report's design, as the zero-dynamics transcription states --
    def clearance(self, foot: str, height: float, start: float = 0.0, scuff: bool = False) -> None:
        """The foot above :func:`~pinleg.optimize.hzd.clearance_profile` at interior samples.

        ``s`` is the node's phase (it moves with the node's ``θ``, so the profile is
        continuous in ``s``), as in :meth:`pinleg.optimize.hzd.ZeroDynamicsGait.clearance`
        [m].
        """
        if not 0.0 <= start < 1.0:
            raise InvalidInput("start", f"need 0 ≤ start < 1, got {start}")
        t = self.t
        if foot not in t.mech.feet:
            raise UnknownName("foot", foot, t.mech.feet, t.mech.name)
        pts = Points(
            t.mech, [(foot_point(t.mech, foot), Point(0, pin.SE3.Identity()))], np.array([2])
        )
        it = self.i_theta

        def above(q, thp, thm):
            s = self.phase_of(q, thp, thm)
            dlt = thm[0] - thp[0]
            g, dg = clearance_profile(s, height, start, scuff)
            jq = pts.jacobian(q).copy()
            jq[0, it] -= dg / dlt
            return pts.position(q) - g, [
                jq,
                np.array([[dg * (1 - s) / dlt]]),
                np.array([[dg * s / dlt]]),
            ]

        pv = self.pv
        for k in range(1, len(pv.q) - 1):
            t.problem.constrain(
                f"{pv.label(k)}.clearance[{foot}]",
                [pv.q[k], self.theta_plus, self.theta_minus],
                1,
                above,
                0.0,
                np.inf,
            )

    def lifts_off(self, tag: str, foot: str) -> None:
        """The foot's vertical velocity after the impact ``tag`` is upward (it leaves)."""
        t = self.t
        if tag not in t.impacts:
            raise UnknownName("impact", tag, list(t.impacts), t.mech.name)
        vp, _, _ = t.impacts[tag]
        pts = Points(
            t.mech, [(foot_point(t.mech, foot), Point(0, pin.SE3.Identity()))], np.array([2])
        )

        def up(q, v):
            return pts.jacobian(q) @ v, [pts.d_jac_times(q, v), pts.jacobian(q)]

        t.problem.constrain(
            f"{tag}.lifts_off[{foot}]", [self.pv.q[-1], vp], 1, up, 0.0, np.inf, linear=(1,)
        )

    # -- guesses and results ----------------------------------------------------------------
    def set_guess(self, zd: ZeroDynamics, gait: dict[str, np.ndarray]) -> None:
        """A guess from a zero-dynamics gait (:meth:`ZeroDynamicsGait.gait`).

        Curves, the floating states at the transcription's samples (uniform in time), their
        accelerations, the torques, the foot forces and the impact.
        """
        p, pv = self.t.problem, self.pv
        p.set_guess(self.theta_plus, gait["theta_plus"])
        p.set_guess(self.theta_minus, gait["theta_minus"])
        p.set_guess(self.alpha, gait["alpha"])
        t = gait["t"]
        states = [zd.floating_state(q, v) for q, v in zip(gait["q"], gait["v"], strict=True)]
        qf = np.array([x[0] for x in states])
        vf = np.array([x[1] for x in states])
        af = np.gradient(vf, t, axis=0)
        self.t.set_guess(pv.phase.name, t, qf, vf)
        tn = pv.fractions * t[-1]

        def at(arr: np.ndarray, tk: float) -> np.ndarray:
            return np.array([np.interp(tk, t, arr[:, i]) for i in range(arr.shape[1])])

        pts, _ = self.t.points(pv.phase.contacts)
        sel = self.t.selection
        for k, tk in enumerate(tn):
            q, v, a, tau = at(qf, tk), at(vf, tk), at(af, tk), at(gait["u"], tk)
            p.set_guess(pv.a[k], a)
            p.set_guess(pv.tau[k], tau)
            # the held feet's forces that balance the equations of motion (least squares)
            rhs = self.t.dynamics(q, v, a)[0] - sel @ tau
            p.set_guess(pv.forces[k], np.linalg.lstsq(pts.jacobian(q).T, rhs, rcond=None)[0])
        self.t.guess_impacts(pv.phase.name)

    def curves(self, values: dict[str, np.ndarray]) -> tuple[np.ndarray, float, float]:
        """``(α, θ⁺, θ⁻)`` of a solution."""
        return (
            values[self.alpha.name],
            float(values[self.theta_plus.name][0]),
            float(values[self.theta_minus.name][0]),
        )
