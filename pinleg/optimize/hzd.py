"""Gait design on the hybrid zero dynamics (the three-link report), with exact derivatives.

A planar walker with one unactuated degree of freedom ``θ`` (the stance leg's angle, pinned
at the stance foot) walks on virtual constraints ``q_act = h_d(s)``, Bezier curves of degree
``M`` in ``s = (θ − θ⁺)/(θ⁻ − θ⁺)``. On the constraint surface the state is ``(θ, θ̇)`` and

    q = Φ(θ) = (θ, h_d(s)),  q̇ = Φ' θ̇,  q̈ = Φ' θ̈ + Φ'' θ̇²,

so the unactuated row of ``rnea(q, q̇, q̈) = Sᵀ u`` is the zero dynamics
``θ̈ = κ₁(θ) θ̇² + κ₂(θ)`` and the actuated rows give the torques ``u``.

:class:`ZeroDynamicsGait` transcribes one step of it into a
:class:`~pinleg.optimize.nlp.Problem`: the step is sampled at ``N + 1`` values of ``s``
(uniform), each node carrying ``θ̇``, ``θ̈`` and ``u``; ``½θ̇²`` is integrated in ``θ`` by the
trapezoidal rule (``d(½θ̇²)/dθ = θ̈``). Its ends are tied by the swing foot's touchdown at
``θ⁻``, the impact (computed on the floating model: ``D_e(q⁻)(q̇ₑ⁺ − q̇ₑ⁻) = E₂ᵀ Λ``,
``E₂ q̇ₑ⁺ = 0``), the leg relabelling, **impact invariance** (the post-impact state is on the
surface: ``α₀ = q_act⁺`` and ``M (α₁ − α₀)/(θ⁻ − θ⁺) θ̇⁺ = q̇_act⁺``) and periodicity. Decision
variables: ``θ⁻``, ``θ⁺``, all Bezier coefficients, the node rates, accelerations, torques, the
impact's velocities and impulse. Every function is composed from Pinocchio's RNEA and
kinematics derivatives, so the Jacobian is exact (checked against finite differences).

Costs: :meth:`ZeroDynamicsGait.minimize_effort` (the three-link report's ``∫‖u‖ dt``, or
``∫‖u‖² dt``, per step length if asked), :meth:`ZeroDynamicsGait.minimize_cost_of_transport`
(positive actuator work per weight and distance, exact through slacks). Constraints: unilateral
ground force inside a friction pyramid (the stance pivot's reaction, from the centre-of-mass
acceleration), swing-foot clearance, torque bounds from the robot file, a pushing impact
impulse and a lifting trailing foot.
"""

from __future__ import annotations

import functools

import numpy as np
import pinocchio as pin

from pinleg.control.zero_dynamics import ZeroDynamics
from pinleg.dynamics.impact import impact
from pinleg.exceptions import InvalidInput, UnsupportedModel
from pinleg.model.mechanism import Mechanism
from pinleg.numerics.bezier import bernstein
from pinleg.optimize.derivatives import Point, Points, RneaDerivatives, check_model, foot_point
from pinleg.optimize.nlp import Problem, Var


class ZeroDynamicsGait:
    """One periodic step on the hybrid zero dynamics, as a nonlinear program.

    Args:
        pinned: The walker pinned at its stance foot: one unactuated joint (``θ``), the
            others actuated.
        floating: The same walker on a floating base of prismatic joints (the impact is
            computed on it); its other joints are named as ``pinned``'s.
        relabel: ``R`` on ``pinned``'s coordinates (``(nv, nv)``): the state after an impact
            is ``R q⁻``, ``R q̇⁺``.
        stance_foot: The stance foot's name (in ``floating``).
        swing_foot: The swing foot's name (in both).
        degree: Bezier degree ``M``.
        nodes: Number of intervals ``N`` in ``s``.
        direction: ``-1`` if ``θ`` decreases along the step (the three-link report), ``+1``
            otherwise.
        min_rate: ``|θ̇| ≥ min_rate`` at every node [rad/s]: the walker keeps walking.
    """

    def __init__(
        self,
        pinned: Mechanism,
        floating: Mechanism,
        relabel: np.ndarray,
        stance_foot: str,
        swing_foot: str,
        degree: int = 5,
        nodes: int = 40,
        direction: int = -1,
        min_rate: float = 0.05,
    ):
        check_model(pinned, "hybrid zero dynamics")
        check_model(floating, "hybrid zero dynamics")
        if pinned.nv - pinned.n_act != 1:
            raise UnsupportedModel(
                pinned.name,
                "hybrid zero dynamics",
                f"{pinned.nv - pinned.n_act} unactuated coordinates; need 1",
            )
        if direction not in (-1, 1) or degree < 3 or nodes < 2:
            raise InvalidInput("zero dynamics", "direction ±1, degree ≥ 3 and nodes ≥ 2")
        self.pinned, self.floating = pinned, floating
        self.relabel = np.asarray(relabel, dtype=float)
        self.m, self.n = int(degree), int(nodes)
        self.nv, self.n_a = pinned.nv, pinned.n_act
        self.act = np.asarray(pinned.actuated_v)
        self.i_theta = int(np.setdiff1d(np.arange(self.nv), self.act)[0])
        self.direction = direction
        self.rnea = RneaDerivatives(pinned)
        self.s = np.linspace(0.0, 1.0, self.n + 1)
        self.basis = bernstein(self.m, self.s, 2)  # (3, N+1, M+1)
        # ∂(basis @ α)/∂α per node: kron(b_d, I) for d = 0, 1, 2, shape (3, N+1, n_a, ·)
        eye = np.eye(self.n_a)
        self._dbasis = np.einsum("dnk,ij->dnikj", self.basis, eye).reshape(
            3, len(self.s), self.n_a, (self.m + 1) * self.n_a
        )
        # the floating model's columns of the pinned joints, and its base columns
        names_f = list(floating.model.names)
        cols = []
        for jid in range(1, pinned.model.njoints):
            jf = floating.model.joints[names_f.index(pinned.model.names[jid])]
            cols.append(jf.idx_v)
        self.cols_f = np.array(cols)
        self.base_f = np.setdiff1d(np.arange(floating.nv), self.cols_f)
        world = Point(0, pin.SE3.Identity())
        self.swing_pinned = Points(pinned, [(foot_point(pinned, swing_foot), world)])
        self.stance_f = Points(floating, [(foot_point(floating, stance_foot), world)])
        self.swing_f = Points(floating, [(foot_point(floating, swing_foot), world)])
        # planar: keep the rows the feet move in (pivoted at the reference posture)
        rows = np.flatnonzero(np.abs(self.swing_f.jacobian(floating.q0)).max(axis=1) > 1e-9)
        self.stance_f = Points(floating, self.stance_f.pairs, rows)
        self.swing_f = Points(floating, self.swing_f.pairs, rows)
        self.plane = rows  # world axes of the motion (x, z for a walker in the x-z plane)
        self.fd = RneaDerivatives(floating)
        # the ground reaction is the rate of the pinned model's linear momentum less gravity:
        # Pinocchio's centroidal dynamics derivatives in one call (Σ mᵢ a_cᵢ body by body
        # cost a hundred times more)
        model = pinned.model
        self._centroidal = model.createData()
        self.masses = np.array([model.inertias[j].mass for j in range(1, model.njoints)])
        self.gravity = model.gravity.linear.copy()
        self.problem = Problem()
        self._build(min_rate)

    # -- the surface: q, q̇, q̈ of a node and their derivatives -----------------------------
    @property
    def z_sizes(self) -> list[int]:
        """Sizes of the blocks ``(θ⁺, θ⁻, α, θ̇, θ̈)`` a node's state depends on."""
        return [1, 1, (self.m + 1) * self.n_a, 1, 1]

    def node_state(self, j: int, thp, thm, alpha, thd, thdd):
        """``(q, q̇, q̈)`` at node ``j`` and their Jacobians w.r.t. ``(θ⁺, θ⁻, α, θ̇, θ̈)``."""
        b0, b1, b2 = self.basis[:, j]
        _, k1, k2 = self._dbasis[:, j]
        dlt = thm[0] - thp[0]
        s = self.s[j]
        it, act = self.i_theta, self.act
        p0, p1, p2 = b0 @ alpha, b1 @ alpha, b2 @ alpha
        q = np.zeros(self.nv)
        q[it] = thp[0] + s * dlt
        q[act] = p0
        d1 = np.zeros(self.nv)  # Φ'
        d1[it] = 1.0
        d1[act] = p1 / dlt
        d2 = np.zeros(self.nv)  # Φ''
        d2[act] = p2 / dlt**2
        nz = self._nz
        ia = self._ia
        jq = self._jq[j]  # the same at every call (read-only)
        jd1, jd2 = np.zeros((self.nv, nz)), np.zeros((self.nv, nz))
        # ∂(1/Δ)/∂θ⁺ = 1/Δ², ∂(1/Δ)/∂θ⁻ = −1/Δ²; ∂(1/Δ²)/∂θ⁺ = 2/Δ³
        jd1[act, 0] = p1 / dlt**2
        jd1[act, 1] = -p1 / dlt**2
        jd1[act, ia] = k1 / dlt
        jd2[act, 0] = 2 * p2 / dlt**3
        jd2[act, 1] = -2 * p2 / dlt**3
        jd2[act, ia] = k2 / dlt**2
        w, wd = thd[0], thdd[0]
        v = d1 * w
        a = d1 * wd + d2 * w**2
        jv = jd1 * w
        jv[:, -2] += d1
        ja = jd1 * wd + jd2 * w**2
        ja[:, -1] += d1
        ja[:, -2] += 2 * d2 * w
        return (q, v, a), (jq, jv, ja)

    @functools.cached_property
    def _nz(self) -> int:
        return sum(self.z_sizes)

    @functools.cached_property
    def _ia(self) -> slice:
        return slice(2, 2 + (self.m + 1) * self.n_a)

    @functools.cached_property
    def _jq(self) -> list[np.ndarray]:
        """``∂q/∂z`` of each node: constant (``q`` is linear in ``θ⁺, θ⁻, α``), read-only."""
        out = []
        for j in range(self.n + 1):
            jq = np.zeros((self.nv, self._nz))
            s = self.s[j]
            jq[self.i_theta, 0], jq[self.i_theta, 1] = 1.0 - s, s
            jq[self.act, self._ia] = self._dbasis[0, j]
            jq.setflags(write=False)
            out.append(jq)
        return out

    @functools.cached_property
    def _z_slices(self) -> list[slice]:
        ends = np.cumsum(self.z_sizes)
        return [slice(int(e - n), int(e)) for e, n in zip(ends, self.z_sizes, strict=True)]

    def _split(self, jac: np.ndarray) -> list[np.ndarray]:
        return [jac[:, sl] for sl in self._z_slices]

    # -- the program ----------------------------------------------------------------------
    def _build(self, min_rate: float) -> None:
        prob, pinned = self.problem, self.pinned
        q_lo, q_hi = pinned.model.lowerPositionLimit, pinned.model.upperPositionLimit
        it = self.i_theta
        self.theta_plus = prob.variable("theta_plus", 1, q_lo[it], q_hi[it])
        self.theta_minus = prob.variable("theta_minus", 1, q_lo[it], q_hi[it])
        self.alpha = prob.variable(
            "alpha",
            (self.m + 1, self.n_a),
            np.broadcast_to(q_lo[self.act], (self.m + 1, self.n_a)),
            np.broadcast_to(q_hi[self.act], (self.m + 1, self.n_a)),
        )
        rate_lo, rate_hi = (-np.inf, -min_rate) if self.direction < 0 else (min_rate, np.inf)
        effort = pinned.actuator_effort_limits
        self.rate, self.accel, self.u = [], [], []
        for j in range(self.n + 1):
            self.rate.append(prob.variable(f"[{j}].theta_dot", 1, rate_lo, rate_hi))
            self.accel.append(prob.variable(f"[{j}].theta_ddot", 1))
            self.u.append(prob.variable(f"[{j}].u", self.n_a, -effort, effort))
            self._dynamics(j)
        for j in range(self.n):
            self._integrate(j)
        # the step is monotone in θ: θ⁻ on the right side of θ⁺
        prob.constrain(
            "step direction",
            [self.theta_plus, self.theta_minus],
            1,
            lambda p, m: (
                self.direction * (m - p),
                [-self.direction * np.ones((1, 1)), self.direction * np.ones((1, 1))],
            ),
            1e-3,
            np.inf,
            linear=(0, 1),
        )
        self._impact()

    def node_blocks(self, j: int) -> list[Var]:
        """The blocks node ``j``'s state depends on: ``θ⁺, θ⁻, α, θ̇_j, θ̈_j``."""
        return [self.theta_plus, self.theta_minus, self.alpha, self.rate[j], self.accel[j]]

    def _dynamics(self, j: int) -> None:
        sel = np.zeros((self.nv, self.n_a))
        sel[self.act, np.arange(self.n_a)] = 1.0

        def fn(thp, thm, alpha, thd, thdd, u):
            (q, v, a), (jq, jv, ja) = self.node_state(j, thp, thm, alpha, thd, thdd)
            tau, dq, dv, da = self.rnea(q, v, a)
            return tau - sel @ u, [*self._split(dq @ jq + dv @ jv + da @ ja), -sel]

        self.problem.constrain(
            f"[{j}].dynamics", [*self.node_blocks(j), self.u[j]], self.nv, fn, linear=(5,)
        )

    def _integrate(self, j: int) -> None:
        """``½θ̇²_{j+1} − ½θ̇²_j = (θ_{j+1} − θ_j)(θ̈_j + θ̈_{j+1})/2``, ``θ_{j+1} − θ_j = Δ/N``."""
        n = self.n

        def fn(thp, thm, w0, w1, a0, a1):
            dth = (thm[0] - thp[0]) / n
            val = 0.5 * w1**2 - 0.5 * w0**2 - 0.5 * dth * (a0 + a1)
            c = 0.5 * (a0[0] + a1[0]) / n
            h = -0.5 * dth
            return val, [
                np.array([[c]]),
                np.array([[-c]]),
                -w0[None],
                w1[None],
                np.array([[h]]),
                np.array([[h]]),
            ]

        blocks = [
            self.theta_plus,
            self.theta_minus,
            self.rate[j],
            self.rate[j + 1],
            self.accel[j],
            self.accel[j + 1],
        ]
        self.problem.constrain(f"[{j}:{j + 1}].integrate", blocks, 1, fn)

    def _pre_impact(self, thp, thm, alpha, thd):
        """``q⁻``, ``q̇⁻`` (end node) and Jacobians w.r.t. ``(θ⁺, θ⁻, α, θ̇_N)``."""
        (q, v, _), (jq, jv, _) = self.node_state(self.n, thp, thm, alpha, thd, np.zeros(1))
        return q, v, jq[:, :-1], jv[:, :-1]

    def _impact(self) -> None:
        prob, nvf = self.problem, self.floating.nv
        k = len(self.plane)
        self.v_base = prob.variable("impact.v_base_minus", len(self.base_f))
        self.v_plus = prob.variable("impact.v_plus", nvf)
        self.impulse = prob.variable("impact.impulse", k)
        pre = [self.theta_plus, self.theta_minus, self.alpha, self.rate[-1]]
        nz = 3 + (self.m + 1) * self.n_a
        split = [1, 1, (self.m + 1) * self.n_a, 1]

        def floating_minus(thp, thm, alpha, thd, vb):
            q, v, jq, jv = self._pre_impact(thp, thm, alpha, thd)
            qf = np.zeros(nvf)
            qf[self.cols_f] = q
            vf = np.zeros(nvf)
            vf[self.cols_f] = v
            vf[self.base_f] = vb
            jqf = np.zeros((nvf, nz))
            jqf[self.cols_f] = jq
            jvf = np.zeros((nvf, nz + len(self.base_f)))
            jvf[self.cols_f, :nz] = jv
            jvf[self.base_f, nz:] = np.eye(len(self.base_f))
            return qf, vf, jqf, jvf

        def parts(jac):
            return np.split(jac, np.cumsum(split)[:-1], axis=1)

        # the stance foot is at rest just before the impact (this fixes the base velocity)
        def at_rest(thp, thm, alpha, thd, vb):
            qf, vf, jqf, jvf = floating_minus(thp, thm, alpha, thd, vb)
            jac = self.stance_f.jacobian(qf)
            d = self.stance_f.d_jac_times(qf, vf) @ jqf + jac @ jvf[:, :nz]
            return jac @ vf, [*parts(d), jac @ jvf[:, nz:]]

        prob.constrain("impact.stance_at_rest", [*pre, self.v_base], k, at_rest)

        def momentum(thp, thm, alpha, thd, vb, vp, lam):
            qf, vf, jqf, jvf = floating_minus(thp, thm, alpha, thd, vb)
            mx, dmx = self.fd.mass_times(qf, vp - vf)
            mass = self.fd.mass(qf)
            jac = self.swing_f.jacobian(qf)
            dq = dmx - self.swing_f.d_jac_transpose_times(qf, lam)
            d = dq @ jqf - mass @ jvf[:, :nz]
            return mx - jac.T @ lam, [*parts(d), -mass @ jvf[:, nz:], mass, -jac.T]

        prob.constrain(
            "impact.momentum", [*pre, self.v_base, self.v_plus, self.impulse], nvf, momentum
        )

        def stopped(thp, thm, alpha, thd, vp):
            qf, _, jqf, _ = floating_minus(thp, thm, alpha, thd, np.zeros(len(self.base_f)))
            jac = self.swing_f.jacobian(qf)
            return jac @ vp, [*parts(self.swing_f.d_jac_times(qf, vp) @ jqf), jac]

        prob.constrain("impact.swing_stops", [*pre, self.v_plus], k, stopped)

        # touchdown: the swing foot on the ground at θ⁻
        def touchdown(thp, thm, alpha, thd):
            q, _, jq, _ = self._pre_impact(thp, thm, alpha, thd)
            val = self.swing_pinned.position(q)[2:3]
            return val, parts(self.swing_pinned.jacobian(q)[2:3] @ jq)

        prob.constrain("touchdown", pre, 1, touchdown)
        # relabelled post-impact state on the surface at s = 0, and the cycle
        r = self.relabel
        it, act = self.i_theta, self.act

        def post_config(thp, thm, alpha, thd):  # (θ⁺, α₀) = (R q⁻)
            q, _, jq, _ = self._pre_impact(thp, thm, alpha, thd)
            rq = r @ q
            target = np.concatenate([[thp[0]], alpha[0]])
            got = np.concatenate([[rq[it]], rq[act]])
            jt = np.zeros((1 + self.n_a, nz))
            jt[0, 0] = 1.0
            jt[1:, 2 : 2 + self.n_a] = np.eye(self.n_a)
            jg = np.vstack([(r @ jq)[it : it + 1], (r @ jq)[act]])
            return target - got, parts(jt - jg)

        prob.constrain("invariance.configuration", pre, 1 + self.n_a, post_config)

        def post_velocity(thp, thm, alpha, th0, vp):  # R v⁺ = Φ'(0) θ̇_0 on the surface
            (_, v, _), (_, jv, _) = self.node_state(0, thp, thm, alpha, th0, np.zeros(1))
            rv = r @ vp[self.cols_f]
            jr = np.zeros((self.nv, nvf))
            jr[:, self.cols_f] = r
            return v - rv, [*parts(jv[:, :-1]), -jr]

        prob.constrain(
            "invariance.velocity",
            [self.theta_plus, self.theta_minus, self.alpha, self.rate[0], self.v_plus],
            self.nv,
            post_velocity,
        )

    # -- costs and constraints ------------------------------------------------------------
    def _time_weights(self, thp, thm, thd_all):
        """Trapezoidal weights ``w_j`` with ``∫ f dt ≈ Σ w_j f_j`` (``dt = dθ/θ̇``).

        Also their derivatives w.r.t. ``θ⁺``, ``θ⁻`` and each ``θ̇_j``.
        """
        n = self.n
        base = np.ones(n + 1)
        base[0] = base[-1] = 0.5
        dth = (thm - thp) / n
        w = base * dth / thd_all
        return w, -base / n / thd_all, base / n / thd_all, -base * dth / thd_all**2

    def minimize_effort(
        self,
        power: int = 1,
        per_step_length: bool = False,
        smoothing: float = 1e-6,
        weight: float = 1.0,
    ) -> None:
        """Minimize ``∫ ‖u‖ dt`` (``power=1``, the three-link report's cost) or ``∫ ‖u‖² dt``.

        The integral is over the step, optionally divided by the step length (the swing
        foot's ``x`` at touchdown).
        """
        if power not in (1, 2):
            raise InvalidInput("power", f"1 or 2, got {power}")
        n = self.n
        blocks = [self.theta_plus, self.theta_minus, *self.rate, *self.u]
        if per_step_length:
            blocks += [self.alpha]

        def fn(thp, thm, *rest):
            rates = np.array([r[0] for r in rest[: n + 1]])
            us = np.array(rest[n + 1 : 2 * n + 2])
            w, dwp, dwm, dwr = self._time_weights(thp[0], thm[0], rates)
            if power == 2:
                f = np.sum(us**2, axis=1)
                df = 2 * us
            else:
                norm = np.sqrt(np.sum(us**2, axis=1) + smoothing**2)
                f, df = norm - smoothing, us / norm[:, None]
            total = float(w @ f)
            grads = [
                np.array([dwp @ f]),
                np.array([dwm @ f]),
                *[np.array([x]) for x in dwr * f],
                *[w[j] * df[j] for j in range(n + 1)],
            ]
            if not per_step_length:
                return total, grads
            length, dlen = self._step_length(thp, thm, rest[-1])
            grads = [g / length for g in grads] + [-total / length**2 * dlen[2]]
            grads[0] = grads[0] - total / length**2 * dlen[0]
            grads[1] = grads[1] - total / length**2 * dlen[1]
            return total / length, grads

        self.problem.minimize(
            f"effort{power}" + ("/length" if per_step_length else ""), blocks, fn, weight
        )

    def minimize_cost_of_transport(self, weight: float = 1.0) -> None:
        """Minimize the cost of transport ``∫ Σᵢ max(uᵢ q̇ᵢ, 0) dt / (m g L)``.

        It is the positive actuator work per weight and step length ``L``.

        Exact through slacks ``pᵢ ≥ uᵢ q̇ᵢ``, ``pᵢ ≥ 0`` at every node (at the optimum each is
        the positive part: the cost pushes it down onto the larger bound).
        """
        n, prob, act = self.n, self.problem, self.act
        slacks = []
        for j in range(n + 1):
            p = prob.variable(f"[{j}].positive_power", self.n_a, 0.0, np.inf)
            slacks.append(p)

            def above(thp, thm, alpha, thd, thdd, u, pw, j=j):
                (_, v, _), (_, jv, _) = self.node_state(j, thp, thm, alpha, thd, thdd)
                va = v[act]
                return pw - u * va, [
                    *self._split(-u[:, None] * jv[act]),
                    -np.diag(va),
                    np.eye(self.n_a),
                ]

            prob.constrain(
                f"[{j}].positive_power",
                [*self.node_blocks(j), self.u[j], p],
                self.n_a,
                above,
                0.0,
                np.inf,
                linear=(6,),
            )
        weight_force = float(self.masses.sum() * np.linalg.norm(self.gravity))

        def fn(thp, thm, alpha, *rest):
            rates = np.array([r[0] for r in rest[: n + 1]])
            power = np.array([np.sum(x) for x in rest[n + 1 :]])
            w, dwp, dwm, dwr = self._time_weights(thp[0], thm[0], rates)
            work = float(w @ power)
            length, dlen = self._step_length(thp, thm, alpha)
            den = weight_force * length
            cot = work / den
            g_p = np.array([dwp @ power]) / den - cot / length * dlen[0]
            g_m = np.array([dwm @ power]) / den - cot / length * dlen[1]
            g_a = -cot / length * dlen[2]
            return cot, [
                g_p,
                g_m,
                g_a,
                *[np.array([x]) for x in dwr * power / den],
                *[np.full(self.n_a, w[j] / den) for j in range(n + 1)],
            ]

        prob.minimize(
            "cost_of_transport",
            [self.theta_plus, self.theta_minus, self.alpha, *self.rate, *slacks],
            fn,
            weight,
        )

    def _step_length(self, thp, thm, alpha):
        """Swing foot ``x`` at touchdown (stance foot at the origin) and its gradients."""
        q, _, jq, _ = self._pre_impact(thp, thm, alpha, np.ones(1))
        x = self.swing_pinned.position(q)[0]
        jac = self.swing_pinned.jacobian(q)[0] @ jq
        return abs(x), [
            np.sign(x) * jac[0:1],
            np.sign(x) * jac[1:2],
            np.sign(x) * jac[2 : 2 + (self.m + 1) * self.n_a],
        ]

    def ground_reaction(self, j: int, thp, thm, alpha, thd, thdd):
        """The stance foot's ground force ``F = Σ mᵢ a_cᵢ − m g`` at node ``j``.

        World axes, the motion's plane rows; with its Jacobian w.r.t. ``(θ⁺, θ⁻, α, θ̇, θ̈)``.
        """
        (q, v, a), (jq, jv, ja) = self.node_state(j, thp, thm, alpha, thd, thdd)
        model, data = self.pinned.model, self._centroidal
        _, dq, dv, da = pin.computeCentroidalDynamicsDerivatives(model, data, q, v, a)
        force = data.dhg.linear - self.masses.sum() * self.gravity  # ḣ linear = Σ mᵢ a_cᵢ
        jac = dq[:3] @ jq + dv[:3] @ jv + da[:3] @ ja
        return force[self.plane], jac[self.plane]

    def friction(self, mu: float) -> None:
        """``F_z ≥ 0`` and ``|F_x| ≤ μ F_z`` at every node, and on the impact impulse."""
        if not mu >= 0:
            raise InvalidInput("mu", f"need μ ≥ 0, got {mu}")
        iz = int(np.flatnonzero(self.plane == 2)[0])
        ix = int(np.flatnonzero(self.plane != 2)[0])
        cone = np.zeros((3, len(self.plane)))
        cone[0, iz] = 1.0
        cone[1, iz], cone[1, ix] = mu, 1.0
        cone[2, iz], cone[2, ix] = mu, -1.0
        for j in range(self.n + 1):

            def fn(*z, j=j):
                f, jac = self.ground_reaction(j, *z)
                return cone @ f, self._split(cone @ jac)

            self.problem.constrain(f"[{j}].friction", self.node_blocks(j), 3, fn, 0.0, np.inf)
        self.problem.constrain(
            "impact.friction",
            [self.impulse],
            3,
            lambda lam: (cone @ lam, [cone]),
            0.0,
            np.inf,
            linear=(0,),
        )

        # the trailing (old stance) foot leaves the ground after the impact
        def lifts(vp, thp, thm, alpha, thd):
            q, _, jq, _ = self._pre_impact(thp, thm, alpha, thd)
            qf = np.zeros(self.floating.nv)
            qf[self.cols_f] = q
            jac = self.stance_f.jacobian(qf)
            d = self.stance_f.d_jac_times(qf, vp)[:, self.cols_f] @ jq
            blocks = np.split(d[iz : iz + 1], np.cumsum([1, 1, (self.m + 1) * self.n_a])[:], axis=1)
            return (jac @ vp)[iz : iz + 1], [jac[iz : iz + 1], *blocks]

        self.problem.constrain(
            "impact.trailing_foot_lifts",
            [self.v_plus, self.theta_plus, self.theta_minus, self.alpha, self.rate[-1]],
            1,
            lifts,
            0.0,
            np.inf,
        )

    def clearance(self, height: float, start: float = 0.0, scuff: bool = False) -> None:
        """The swing foot above :func:`clearance_profile` at the interior nodes [m].

        A walker without knees cannot lift its swing foot while the swing leg passes the
        stance leg: at mid-step both are near vertical and the foot touches the ground
        tangentially, so ``z ≥ 0`` there is a stiff constraint whose value between the
        nodes the transcription does not see. ``start = 0.5`` asks for clearance only once
        the swing foot is ahead; ``scuff=True`` lets the foot below the ground before
        ``start`` (compass-gait models let it pass through the ground at mid-step).
        """
        if not 0.0 <= start < 1.0:
            raise InvalidInput("start", f"need 0 ≤ start < 1, got {start}")
        for j in range(1, self.n):
            floor = clearance_profile(self.s[j], height, start, scuff)[0]

            def fn(thp, thm, alpha, thd, thdd, j=j):
                (q, _, _), (jq, _, _) = self.node_state(j, thp, thm, alpha, thd, thdd)
                z = self.swing_pinned.position(q)[2:3]
                return z, self._split(self.swing_pinned.jacobian(q)[2:3] @ jq)

            self.problem.constrain(f"[{j}].clearance", self.node_blocks(j), 1, fn, floor, np.inf)

    # -- guesses and results --------------------------------------------------------------
    def invariant_curves(
        self, zd: ZeroDynamics, theta_minus: float, interior: np.ndarray, end: np.ndarray
    ) -> tuple[np.ndarray, float]:
        """Complete Bezier coefficients by impact invariance; returns ``(α, θ⁺)``.

        From ``α₂ … α_{M−1}`` (``interior``) and ``α_M`` (``end``): ``α₀ = (R q⁻)_act``,
        ``α₁`` from the post-impact velocity.
        """
        m = self.m
        alpha = np.zeros((m + 1, self.n_a))
        alpha[2:m] = interior
        alpha[m] = end
        q_minus = np.zeros(self.nv)
        q_minus[self.i_theta], q_minus[self.act] = theta_minus, end
        q_plus = self.relabel @ q_minus
        theta_plus = float(q_plus[self.i_theta])
        alpha[0] = alpha[1] = q_plus[self.act]
        _, d1, _ = zd.surface(alpha, theta_plus, theta_minus, 1.0)  # needs α_{M-1}, α_M only
        qf, vf = zd.floating_state(q_minus, d1)
        res = impact(self.floating, qf, vf, contacts=[zd.swing_foot], actuators="free")
        v_plus = self.relabel @ res.v_plus[self.cols_f]
        alpha[1] = (
            alpha[0] + (theta_minus - theta_plus) / m * v_plus[self.act] / v_plus[self.i_theta]
        )
        return alpha, theta_plus

    def set_guess(
        self,
        zd: ZeroDynamics,
        alpha: np.ndarray,
        theta_plus: float,
        theta_minus: float,
        rate_minus: float | None = None,
    ) -> None:
        """A consistent guess from curves.

        The zero dynamics integrated over the step (from the restricted Poincaré map's fixed
        point, or from ``rate_minus``), the torques that hold the surface, and the impact.
        """
        p = self.problem
        p.set_guess(self.theta_minus, theta_minus)
        p.set_guess(self.theta_plus, theta_plus)
        p.set_guess(self.alpha, alpha)
        step = zd.step(alpha, theta_plus, theta_minus, samples=self.n + 1)
        zeta_minus = step.fixed_point if rate_minus is None else 0.5 * rate_minus**2
        if not zeta_minus > 0:
            zeta_minus = 0.5
        zeta_plus = step.delta**2 * zeta_minus
        zeta = np.maximum(zd.step(alpha, theta_plus, theta_minus, zeta_plus, self.n + 1).zeta, 1e-3)
        rates = self.direction * np.sqrt(2 * zeta)
        for j, s in enumerate(self.s):
            k1, k2 = zd.kappa(alpha, theta_plus, theta_minus, s)
            p.set_guess(self.rate[j], rates[j])
            p.set_guess(self.accel[j], k1 * rates[j] ** 2 + k2)
            p.set_guess(self.u[j], zd.torques(alpha, theta_plus, theta_minus, s, rates[j]))
        q, d1, _ = zd.surface(alpha, theta_plus, theta_minus, 1.0)
        qf, vf = zd.floating_state(q, d1 * rates[-1])
        res = impact(self.floating, qf, vf, contacts=[zd.swing_foot], actuators="free")
        p.set_guess(self.v_base, vf[self.base_f])
        p.set_guess(self.v_plus, res.v_plus)
        p.set_guess(self.impulse, np.asarray(res.contact_impulses).reshape(-1, 3)[0][self.plane])

    def set_guess_from(self, other: ZeroDynamicsGait, values: dict[str, np.ndarray]) -> None:
        """Warm start from another transcription's solution: solve coarse, then refine.

        Node values are interpolated in ``s``.
        """
        p = self.problem
        for name in (
            "theta_plus",
            "theta_minus",
            "alpha",
            "impact.v_base_minus",
            "impact.v_plus",
            "impact.impulse",
        ):
            p.set_guess(name, values[name])
        for mine, theirs in ((self.rate, other.rate), (self.accel, other.accel), (self.u, other.u)):
            nodes = np.array([values[v.name] for v in theirs])
            for j, var in enumerate(mine):
                p.set_guess(
                    var,
                    np.array(
                        [np.interp(self.s[j], other.s, nodes[:, i]) for i in range(nodes.shape[1])]
                    ),
                )

    def gait(self, values: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        """The step of a solution: ``s, θ, θ̇, θ̈, q, v, a, u, t`` per node, and ``α``, ``θ±``."""
        thp, thm = values["theta_plus"], values["theta_minus"]
        alpha = values["alpha"]
        rates = np.array([values[r.name][0] for r in self.rate])
        accel = np.array([values[a.name][0] for a in self.accel])
        states = [
            self.node_state(j, thp, thm, alpha, rates[j : j + 1], accel[j : j + 1])[0]
            for j in range(self.n + 1)
        ]
        w, *_ = self._time_weights(thp[0], thm[0], rates)
        # time at the nodes: cumulative trapezoid of dθ/θ̇
        dth = (thm[0] - thp[0]) / self.n
        t = np.concatenate([[0.0], np.cumsum(0.5 * dth * (1 / rates[:-1] + 1 / rates[1:]))])
        return {
            "s": self.s,
            "theta": np.array([q[self.i_theta] for q, _, _ in states]),
            "theta_dot": rates,
            "theta_ddot": accel,
            "q": np.array([x[0] for x in states]),
            "v": np.array([x[1] for x in states]),
            "a": np.array([x[2] for x in states]),
            "u": np.array([values[u.name] for u in self.u]),
            "t": t,
            "alpha": alpha,
            "theta_plus": thp[0],
            "theta_minus": thm[0],
        }


def clearance_profile(s: float, height: float, start: float, scuff: bool) -> tuple[float, float]:
    """The swing foot's lowest allowed height at phase ``s`` and its ``s``-derivative [m].

    ``height · 4u(1 − u)`` with ``u = (s − start)/(1 − start)`` where ``u > 0``: zero at
    ``start`` and at touchdown, ``height`` half way. Before ``start`` the ground (``0``), or
    with ``scuff`` the line ``height · 4u`` continuing the parabola with its slope (below the
    ground: a foot that passes through it at mid-step). Both are continuous in ``s``, which
    a transcription whose nodes move in ``s`` needs.
    """
    u = (s - start) / (1.0 - start)
    du = 1.0 / (1.0 - start)
    if u > 0:
        return height * 4 * u * (1 - u), height * 4 * (1 - 2 * u) * du
    if scuff:
        return height * 4 * u, height * 4 * du
    return 0.0, 0.0
