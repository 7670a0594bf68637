"""Direct multiple shooting of a gait under a parametrised feedback law.

Collocation (:class:`~pinleg.optimize.collocation.Transcription`) makes every node's torque
a decision variable. When the torques come from a controller with a few parameters (the
Bezier coefficients of virtual constraints tracked by PD, a CPG's gains), the natural
question is the controller's: which parameters give a periodic, efficient gait of the
*closed loop*? :class:`MultipleShooting` answers it. Each phase is cut into ``N``
segments; each segment integrates the constrained dynamics under the law
``τ = law(q, v, p)`` with ``K`` fixed RK4 steps from its start state, a decision variable;
the segments join by continuity, phases by the same impacts and joins as collocation.

**Exact derivatives of the discrete flow.** The derivative of one RK4 step is the chain
rule through its four stages; each stage's accelerations and constraint forces come from
:class:`~pinleg.optimize.derivatives.ConstrainedDynamics` (the implicit function theorem on
the inverse dynamics, so loops and held feet stay exact) and the law's own Jacobians. So
the Jacobians IPOPT sees are those of the map it evaluates, to rounding: no finite
differences, and the phase duration ``T`` (``h = T / (N K)``) is differentiated too.

**The constraints at segment ends.** RK4 keeps ``J a + J̇ v = 0`` but lets ``φ(q)`` and
``J v`` drift by its own error. A segment's end state is projected as the collocation
nodes are (Posa's correction): ``x_{k+1} = Φ(x_k) + (J(q_{k+1})ᵀ γ_q, J(q_{k+1})ᵀ γ_v)``
with the node's position and velocity constraints, so every node is on the loops and the
count stays square; ``γ`` is of the order of RK4's error.

Costs integrate along the flow (``∫ ‖τ‖² dt`` is a quadrature state of the same RK4);
torque limits and friction cones hold at the nodes. The Hessian is IPOPT's quasi-Newton
one by default (:data:`SHOOTING_OPTIONS`): a difference of the exact Jacobians would cost
a flow per variable.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

import numpy as np

from pinleg._api import keyword_only
from pinleg.exceptions import InvalidInput
from pinleg.model.mechanism import Mechanism
from pinleg.optimize.collocation import ImpactJoin, Phase, PhaseVars, Transcription
from pinleg.optimize.derivatives import ConstrainedDynamics, Points, check_model
from pinleg.optimize.nlp import Var
from pinleg.optimize.outputs import BezierOutputs
from pinleg.optimize.terms import cone_rows, distance_term

#: IPOPT options for shooting problems (over :data:`~pinleg.optimize.nlp.DEFAULT_OPTIONS`).
SHOOTING_OPTIONS: dict[str, object] = {}


class TorqueLaw(Protocol):
    """A feedback law ``τ = law(q, v, p)`` with its Jacobians.

    ``size`` is the number of parameters; ``law(q, v, p)`` returns ``(τ, ∂τ/∂q, ∂τ/∂v,
    ∂τ/∂p)`` with ``τ`` in ``mech.actuators`` order.
    """

    size: int

    # optional: bounds() -> (lower, upper) of the parameters

    def __call__(
        self, q: np.ndarray, v: np.ndarray, p: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(τ, ∂τ/∂q, ∂τ/∂v, ∂τ/∂p)``."""
        ...


class OutputPD:
    """PD tracking of Bezier virtual constraints: ``τ = −K_p y − K_d ẏ``.

    ``y = q_out − h_d(s)`` (:class:`~pinleg.optimize.outputs.BezierOutputs`), one output per
    actuator, ``s = (θ − θ⁺)/(θ⁻ − θ⁺)`` over a fixed range. The parameters are the Bezier
    coefficients ``α`` flattened row by row (:meth:`pack`, :meth:`unpack`). The range is not
    a parameter: a polynomial stays a polynomial of the same degree under an affine change of
    ``s``, so ``θ±`` and ``α`` together would describe each law twice over (two flat
    directions of any cost). High gains approach the hybrid zero dynamics; finite ones are
    what a robot runs.

    Args:
        mech: The mechanism.
        theta: The phase variable's joint.
        outputs: The actuated joints, one per actuator (any order).
        theta_plus: ``θ`` where ``s = 0`` [rad].
        theta_minus: ``θ`` where ``s = 1`` [rad].
        degree: Bezier degree ``M``.
        kp: Proportional gain [N·m/rad].
        kd: Derivative gain [N·m·s/rad].
    """

    @keyword_only
    def __init__(
        self,
        mech: Mechanism,
        theta: str,
        outputs: Sequence[str],
        *,
        theta_plus: float,
        theta_minus: float,
        degree: int = 5,
        kp: float = 400.0,
        kd: float = 40.0,
    ):
        self.curve = BezierOutputs(mech, theta, outputs, degree=degree)
        act = [int(i) for i in mech.actuated_v]
        if sorted(int(i) for i in self.curve.out) != sorted(act):
            raise InvalidInput(
                "outputs", f"need one output per actuator {list(mech.actuators)}, got {outputs}"
            )
        if not (kp > 0 and kd >= 0):
            raise InvalidInput("gains", f"need kp > 0 and kd ≥ 0, got {kp}, {kd}")
        if not (np.isfinite(theta_plus) and np.isfinite(theta_minus) and theta_plus != theta_minus):
            raise InvalidInput("phase", f"need finite θ⁺ ≠ θ⁻, got {theta_plus}, {theta_minus}")
        self.kp, self.kd = float(kp), float(kd)
        self.theta = (np.array([float(theta_plus)]), np.array([float(theta_minus)]))
        self.rows = [list(self.curve.out).index(i) for i in act]  # output row per actuator
        self.shape = (self.curve.m + 1, self.curve.n_o)
        self.size = self.shape[0] * self.shape[1]

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Parameter bounds: ``α`` within the outputs' joint limits."""
        model = self.curve.mech.model
        out = self.curve.out
        return (
            self.pack(np.broadcast_to(model.lowerPositionLimit[out], self.shape)),
            self.pack(np.broadcast_to(model.upperPositionLimit[out], self.shape)),
        )

    def pack(self, alpha: np.ndarray) -> np.ndarray:
        """The parameter vector of curves ``α`` (``(M + 1, n_o)``)."""
        return np.asarray(alpha, float).reshape(self.shape).ravel().copy()

    def unpack(self, p: np.ndarray) -> np.ndarray:
        """``α`` of a parameter vector."""
        return np.asarray(p).reshape(self.shape)

    def __call__(self, q, v, p):
        """``(τ, ∂τ/∂q, ∂τ/∂v, ∂τ/∂p)``."""
        alpha, (thp, thm) = p.reshape(self.shape), self.theta
        y, jy = self.curve.output(0, q, v, v, thp, thm, alpha)
        yd, jyd = self.curve.output(1, q, v, v, thp, thm, alpha)
        r, kp, kd = self.rows, self.kp, self.kd
        tau = -(kp * y + kd * yd)[r]
        d_q = -(kp * jy[0] + kd * jyd[0])[r]
        d_v = -(kd * jyd[1])[r]
        d_p = -(kp * jy[5] + kd * jyd[5])[r]
        return tau, d_q, d_v, d_p


class _Flow:
    """One phase's segment map ``(x, p, T) -> (x⁺, ∫‖τ‖² dt)`` by ``K`` RK4 steps.

    With its exact Jacobian w.r.t. ``z = (x, p, T)``; the last few evaluations are cached.
    """

    def __init__(self, t: MultipleShooting, pts: Points, segments: int):
        self.dyn = ConstrainedDynamics(t.mech, pts, t.selection)
        self.law, self.nv, self.np = t.law, t.nv, t.law.size
        self.k, self.n = t.steps, segments
        self._cache: dict[bytes, tuple] = {}

    def rates(self, x: np.ndarray, p: np.ndarray):
        """``(ẋ, L = ‖τ‖², ∂ẋ/∂x, ∂ẋ/∂p, ∂L/∂x, ∂L/∂p)``."""
        nv = self.nv
        q, v = x[:nv], x[nv:]
        tau, tq, tv, tp = self.law(q, v, p)
        a, _, aq, av, at = self.dyn(q, v, tau)
        at = at[:nv]
        f_x = np.zeros((2 * nv, 2 * nv))
        f_x[:nv, nv:] = np.eye(nv)
        f_x[nv:, :nv] = aq[:nv] + at @ tq
        f_x[nv:, nv:] = av[:nv] + at @ tv
        f_p = np.zeros((2 * nv, self.np))
        f_p[nv:] = at @ tp
        l_x = 2 * tau @ np.hstack([tq, tv])
        return np.concatenate([v, a]), float(tau @ tau), f_x, f_p, l_x, 2 * tau @ tp

    def __call__(self, x: np.ndarray, p: np.ndarray, duration: float):
        """``(x⁺, c, ∂x⁺/∂z, ∂c/∂z)``, ``z = (x, p, T)``."""
        key = np.concatenate([x, p, [duration]]).tobytes()
        if key in self._cache:
            return self._cache[key]
        nx, npar = 2 * self.nv, self.np
        nz = nx + npar + 1
        h = duration / (self.n * self.k)
        dh = np.zeros(nz)
        dh[-1] = 1.0 / (self.n * self.k)
        x = x.copy()
        dx = np.zeros((nx, nz))
        dx[:, :nx] = np.eye(nx)
        c, dc = 0.0, np.zeros(nz)
        for _ in range(self.k):
            ks: list[np.ndarray] = []
            dks: list[np.ndarray] = []
            ls: list[float] = []
            dls: list[np.ndarray] = []
            for stage, frac in enumerate((0.0, 0.5, 0.5, 1.0)):
                if stage == 0:
                    y, dy = x, dx
                else:
                    y = x + frac * h * ks[-1]
                    dy = dx + frac * (h * dks[-1] + np.outer(ks[-1], dh))
                f, lv, f_x, f_p, l_x, l_p = self.rates(y, p)
                df = f_x @ dy
                df[:, nx : nx + npar] += f_p
                dl = l_x @ dy
                dl[nx : nx + npar] += l_p
                ks.append(f)
                dks.append(df)
                ls.append(lv)
                dls.append(dl)
            w = (1.0, 2.0, 2.0, 1.0)
            incr = sum(wi * ki for wi, ki in zip(w, ks, strict=True)) / 6
            d_incr = sum(wi * di for wi, di in zip(w, dks, strict=True)) / 6
            x = x + h * incr
            dx = dx + h * d_incr + np.outer(incr, dh)
            l_incr = sum(wi * li for wi, li in zip(w, ls, strict=True)) / 6
            dl_incr = sum(wi * di for wi, di in zip(w, dls, strict=True)) / 6
            c += h * l_incr
            dc = dc + h * dl_incr + l_incr * dh
        out = (x, c, dx, dc)
        if len(self._cache) > 256:
            self._cache.clear()
        self._cache[key] = out
        return out


class MultipleShooting(Transcription):
    """A gait of phases and resets, each phase integrated under a feedback law.

    The layout and joins are those of :class:`~pinleg.optimize.collocation.Transcription`
    (phases, impacts, cycles, anchors, ``free`` coordinates); a phase's ``nodes`` are its
    segments' ends (``N + 1`` states). The law's parameters are one block,
    :attr:`parameters`. Costs: :meth:`minimize_effort`; constraints: torque limits at the
    nodes (from the robot file, always), :meth:`friction_cone`, and the state terms of
    :mod:`pinleg.optimize.terms` (``clearance``, ``displacement``, ``average_speed``).

    Args:
        mech: The mechanism (flat coordinates).
        phases: The phases in order.
        law: The feedback law (:class:`TorqueLaw`, e.g. :class:`OutputPD`).
        joins: As for :class:`~pinleg.optimize.collocation.Transcription`.
        cycle: As for :class:`~pinleg.optimize.collocation.Transcription`.
        free: As for :class:`~pinleg.optimize.collocation.Transcription`.
        steps: RK4 steps per segment ``K``.
    """

    @keyword_only
    def __init__(
        self,
        mech: Mechanism,
        phases: Sequence[Phase],
        law: TorqueLaw,
        *,
        joins: Sequence[ImpactJoin | None] = (),
        cycle: ImpactJoin | str | None = None,
        free: Sequence[str] = (),
        steps: int = 10,
    ):
        if steps < 1:
            raise InvalidInput("steps", f"need at least one RK4 step per segment, got {steps}")
        self.law, self.steps = law, int(steps)
        self.flows: dict[str, _Flow] = {}
        self._points: dict[str, Points] = {}
        check_model(mech, "multiple shooting")  # its RK4 steps add q + h v: flat coordinates
        super().__init__(mech, phases, joins=joins, cycle=cycle, free=free)
        self.method = "multiple-shooting"
        self.problem.options.update(SHOOTING_OPTIONS)

    def _declare(self) -> None:
        lo, hi = getattr(self.law, "bounds", lambda: (-np.inf, np.inf))()
        self.parameters: Var = self.problem.variable("parameters", self.law.size, lo, hi)

    def _add_phase(self, ph: Phase, entry: ImpactJoin | str | None, prev: Phase | None) -> None:
        prob, mech, nv = self.problem, self.mech, self.nv
        pv, pts, n_loop_rows, kept = self._begin_phase(ph, entry, prev)
        q_lo, q_hi = mech.model.lowerPositionLimit, mech.model.upperPositionLimit
        v_max = mech.model.velocityLimit
        n = ph.nodes
        pv.fractions = np.linspace(0.0, 1.0, n + 1)
        pv.weights = np.full(n + 1, 1.0 / n)
        pv.weights[[0, -1]] = 0.5 / n
        skip = self._skipped_rows(pts, pv.foot_rows, n_loop_rows, entry, kept)
        for k in range(n + 1):
            tag = pv.label(k)
            pv.q.append(prob.variable(f"{tag}.q", nv, q_lo, q_hi, mech.q0))
            pv.v.append(prob.variable(f"{tag}.v", nv, -v_max, v_max))
            self._node(tag, pv, k, pts, n_loop_rows, skip if k == 0 else None, kinematic_only=True)
        flow = _Flow(self, pts, n)
        self.flows[ph.name], self._points[ph.name] = flow, pts
        for k in range(n):
            self._segment(f"{ph.name}[{k}:{k + 1}]", pv, k, pts, flow)
        self._torque_limits(pv, flow)
        self.vars[ph.name] = pv

    def _segment(self, tag: str, pv: PhaseVars, k: int, pts: Points, flow: _Flow) -> None:
        nv, n_c, npar = self.nv, pts.size, self.law.size
        gq = self.problem.variable(f"{tag}.gamma_q", n_c)
        gv = self.problem.variable(f"{tag}.gamma_v", n_c)

        def continuity(q0, v0, p, dur, q1, v1, g_q, g_v):
            x1, _, dx, _ = flow(np.concatenate([q0, v0]), p, dur[0])
            val = np.concatenate([q1, v1]) - x1
            d_q1 = np.vstack([np.eye(nv), np.zeros((nv, nv))])
            d_gq, d_gv = np.zeros((2 * nv, n_c)), np.zeros((2 * nv, n_c))
            if n_c:
                jac = pts.jacobian(q1)
                val[:nv] -= jac.T @ g_q
                val[nv:] -= jac.T @ g_v
                d_q1[:nv] -= pts.d_jac_transpose_times(q1, g_q)
                d_q1[nv:] -= pts.d_jac_transpose_times(q1, g_v)
                d_gq[:nv], d_gv[nv:] = -jac.T, -jac.T
            d_v1 = np.vstack([np.zeros((nv, nv)), np.eye(nv)])
            return val, [
                -dx[:, :nv],
                -dx[:, nv : 2 * nv],
                -dx[:, 2 * nv : 2 * nv + npar],
                -dx[:, -1:],
                d_q1,
                d_v1,
                d_gq,
                d_gv,
            ]

        blocks = [pv.q[k], pv.v[k], self.parameters, pv.duration, pv.q[k + 1], pv.v[k + 1], gq, gv]
        self.problem.constrain(f"{tag}.flow", blocks, 2 * nv, continuity, linear=(5, 6, 7))

    def _torque_limits(self, pv: PhaseVars, flow: _Flow) -> None:
        effort = self.mech.actuator_effort_limits
        if not np.any(np.isfinite(effort)):
            return
        law = self.law

        def torque(q, v, p):
            tau, tq, tv, tp = law(q, v, p)
            return tau, [tq, tv, tp]

        for k in range(len(pv.q)):
            self.problem.constrain(
                f"{pv.label(k)}.tau",
                [pv.q[k], pv.v[k], self.parameters],
                self.n_act,
                torque,
                -effort,
                effort,
            )

    # -- costs, constraints, results ------------------------------------------------------
    def minimize_effort(self, weight: float = 1.0, per_distance: str | None = None) -> None:
        """Minimize ``∫ ‖τ‖² dt`` over the gait (RK4 quadrature along the flow) [N²·m²·s].

        One term per segment. ``per_distance``: a joint whose coordinate's change over the
        gait divides it.
        """
        dist_blocks, dist = distance_term(self, per_distance) if per_distance else ([], None)
        nv, npar = self.nv, self.law.size
        for name, pv in self.vars.items():
            flow = self.flows[name]
            for k in range(pv.phase.nodes):

                def fn(q, v, dur, p, *ends, flow=flow):
                    _, c, _, dc = flow(np.concatenate([q, v]), p, dur[0])
                    grads = [dc[:nv], dc[nv : 2 * nv], dc[-1:], dc[2 * nv : 2 * nv + npar]]
                    if dist is None:
                        return c, grads
                    d, dg = dist(*ends)
                    d = d if abs(d) > 1e-12 else 1e-12
                    return c / d, [g / d for g in grads] + [-c / d**2 * np.ravel(x) for x in dg]

                blocks = [pv.q[k], pv.v[k], pv.duration, self.parameters, *dist_blocks]
                self.problem.minimize(f"{pv.label(k)}.effort2", blocks, fn, weight)

    def friction_cone(self, mu: float) -> None:
        """Unilateral normal force and the friction pyramid, ground normal ``+z``.

        At the held feet at every node (the forces of the flow's dynamics under the law), and
        on impact impulses.
        """
        if not mu >= 0:
            raise InvalidInput("mu", f"need μ ≥ 0, got {mu}")
        law = self.law
        for name, pv in self.vars.items():
            if not pv.phase.contacts:
                continue
            dyn = self.flows[name].dyn
            nv = self.nv
            a_mat = np.vstack([cone_rows(pv.foot_rows, foot, dyn.n_c, mu) for foot in pv.foot_rows])

            def cone(q, v, p, dyn=dyn, a_mat=a_mat, nv=nv):
                tau, tq, tv, tp = law(q, v, p)
                _, force, dq, dv, dt = dyn(q, v, tau)
                mq, mv, mt = dq[nv:], dv[nv:], dt[nv:]
                return a_mat @ force, [
                    a_mat @ (mq + mt @ tq),
                    a_mat @ (mv + mt @ tv),
                    a_mat @ (mt @ tp),
                ]

            for k in range(len(pv.q)):
                self.problem.constrain(
                    f"{pv.label(k)}.friction",
                    [pv.q[k], pv.v[k], self.parameters],
                    len(a_mat),
                    cone,
                    0.0,
                    np.inf,
                )
        for tag, (_, impulse, rows) in self.impacts.items():
            a_imp = np.vstack([cone_rows(rows, foot, impulse.size, mu) for foot in rows])
            self.problem.constrain(
                f"{tag}.friction",
                [impulse],
                len(a_imp),
                lambda f, a=a_imp: (a @ f, [a]),
                0.0,
                np.inf,
                linear=(0,),
            )

    def trajectory(self, values: dict[str, np.ndarray], phase: str) -> dict[str, np.ndarray]:
        """A phase's nodes from a solution: ``t`` [s], ``q``, ``v``, ``tau`` (the law's)."""
        pv = self.vars[phase]
        dur = float(values[pv.duration.name][0])
        q = np.array([values[x.name] for x in pv.q])
        v = np.array([values[x.name] for x in pv.v])
        p = values[self.parameters.name]
        tau = np.array([self.law(qk, vk, p)[0] for qk, vk in zip(q, v, strict=True)])
        return {"t": pv.fractions * dur, "q": q, "v": v, "tau": tau}
