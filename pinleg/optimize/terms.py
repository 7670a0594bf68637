"""Costs and constraints for a :class:`~pinleg.optimize.collocation.Transcription`.

Each function adds its pieces to ``t.problem`` and returns nothing; combine them freely.
Integrals use the transcription's own quadrature over a phase's samples (trapezoidal, or
Simpson's rule over nodes and midpoints), with the phase duration ``T`` a variable.
Constraints hold at every sample. Every piece carries its exact derivatives.

Costs: :func:`effort` (``∫‖τ‖² dt``, or ``∫‖τ‖ dt`` with ``power=1``, optionally per unit
distance), :func:`positive_work` (``∫ Σ max(τ_i q̇_i, 0) dt``, exact through slack
variables), :func:`cost_of_transport` (positive work over ``m g d``), :func:`hydraulic_supply`
(a constant-pressure supply's energy ``p_s ∫ Σ Q dt``, exact through flow slacks).
Constraints: :func:`friction_cone` (unilateral normal force, pyramid friction at the held
feet and on impact impulses), :func:`clearance` (swing-foot height), :func:`displacement`
(step length or average speed).
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Sequence

import numpy as np
import pinocchio as pin

from pinleg.exceptions import InvalidInput, UnknownName
from pinleg.model.drives import DCMotor, HydraulicCylinder, MotorScaling
from pinleg.numerics.jets import Jet
from pinleg.optimize.collocation import PhaseVars, Transcription
from pinleg.optimize.derivatives import Point, Points, foot_point
from pinleg.optimize.nlp import Var


def _phases(
    t: Transcription, phases: Sequence[str] | None, inputs: bool = False
) -> list[PhaseVars]:
    """The phases named (all by default); ``inputs``: the term needs torque variables."""
    names = list(t.vars) if phases is None else list(phases)
    for name in names:
        if name not in t.vars:
            raise UnknownName("phase", name, list(t.vars), t.mech.name)
        if inputs and not t.vars[name].tau:
            raise InvalidInput(
                "terms",
                f"phase {name!r} has no torque variables (a shooting transcription): use its "
                "own minimize_effort and friction_cone",
            )
    return [t.vars[n] for n in names]


def _coordinate(t: Transcription, joint: str) -> int:
    """The ``q`` index of ``joint`` (or a free-flyer's ``"joint:x"``, its world ``x``)."""
    return t.coordinate(joint)


def distance_term(
    t: Transcription, joint: str
) -> tuple[list[Var], Callable[..., tuple[float, list[np.ndarray]]]]:
    """Blocks and ``(value, grads)`` of the distance covered by ``joint`` over the gait."""
    i = _coordinate(t, joint)
    first, last = t.vars[t.phases[0].name].q[0], t.vars[t.phases[-1].name].q[-1]
    e = np.zeros(t.nq)
    e[i] = 1.0

    def fn(q0, q1):
        return q1[i] - q0[i], [-e, e]

    return [first, last], fn


def _integral(
    t: Transcription, name: str, per_node, phases, weight: float, per_distance: str | None
) -> None:
    """Add ``weight · Σ_phases ∫ per_node dt`` (optionally divided by a distance)."""
    blocks: list[Var] = []
    layout = []
    for pv in _phases(t, phases, inputs=True):
        node_blocks = per_node.blocks(pv)
        layout.append((pv, len(blocks), [len(nb) for nb in node_blocks]))
        blocks.append(pv.duration)
        for nb in node_blocks:
            blocks.extend(nb)
    n_int = len(blocks)
    if per_distance is not None:
        dist_blocks, dist = distance_term(t, per_distance)
        blocks.extend(dist_blocks)

    def fn(*args):
        total = 0.0
        grads = [np.zeros(b.size) for b in blocks]
        pos = 0
        for pv, start, sizes in layout:
            dur = args[start][0]
            w = pv.weights
            pos = start + 1
            for k, size in enumerate(sizes):
                val, g = per_node(*args[pos : pos + size])
                total += dur * w[k] * val
                grads[start] = grads[start] + w[k] * val
                for j, gj in enumerate(g):
                    grads[pos + j] = grads[pos + j] + dur * w[k] * np.ravel(gj)
                pos += size
        if per_distance is None:
            return total, grads
        d, dg = dist(*args[n_int:])
        if abs(d) < 1e-12:
            d = 1e-12
        grads = [g / d for g in grads[:n_int]] + [-total / d**2 * np.ravel(x) for x in dg]
        return total / d, grads

    t.problem.minimize(name, blocks, fn, weight)


class _Effort:
    def __init__(self, power: int, smoothing: float):
        self.power, self.eps = power, smoothing

    def blocks(self, pv: PhaseVars) -> list[list[Var]]:
        return [[tau] for tau in pv.tau]

    def __call__(self, tau):
        if self.power == 2:
            return float(tau @ tau), [2 * tau]
        norm = np.sqrt(tau @ tau + self.eps**2)
        return float(norm - self.eps), [tau / norm]


def effort(
    t: Transcription,
    weight: float = 1.0,
    power: int = 2,
    per_distance: str | None = None,
    phases: Sequence[str] | None = None,
    smoothing: float = 1e-6,
) -> None:
    """Minimize ``∫ ‖τ‖² dt`` (``power=2``) or ``∫ ‖τ‖ dt`` (``power=1``, the three-link report).

    Args:
        t: The transcription.
        weight: Weight in the objective.
        power: 2 or 1. The norm is smoothed as ``√(‖τ‖² + ε²) − ε`` so its gradient exists
            at ``τ = 0``.
        per_distance: A joint whose coordinate's change over the gait divides the integral
            (``"base_x"``: per metre walked).
        phases: The phases integrated over; all by default.
        smoothing: ``ε`` of ``power=1`` [N·m].
    """
    if power not in (1, 2):
        raise InvalidInput("power", f"1 or 2, got {power}")
    _integral(t, f"effort{power}", _Effort(power, smoothing), phases, weight, per_distance)


class _Acceleration:
    def blocks(self, pv: PhaseVars) -> list[list[Var]]:
        return [[a] for a in pv.a]

    def __call__(self, a):
        return float(a @ a), [2 * a]


def acceleration(
    t: Transcription, weight: float = 1.0, phases: Sequence[str] | None = None
) -> None:
    """Minimize ``weight · ∫ ‖a‖² dt``, the tangent accelerations' squares [(m or rad)²/s³].

    A regularisation: a small weight smooths what the rule leaves loose, e.g. the trapezoidal
    rule's ringing on a stiff mode. Measured on Cassie (its achilles rods' SDF damping,
    0.01 N·m·s/rad on their spin's 3.75e-6 kg·m²: a 0.4 ms time constant): the rods' spin
    accelerations alternate ±2e4 rad/s² from node to node without it, ±4e2 with
    ``weight = 1e-6``; it lowers the ringing but does not remove it (dropping that damping
    does, ``Mechanism.with_passive``).

    Args:
        t: The transcription.
        weight: Weight in the objective.
        phases: The phases integrated over; all by default.
    """
    _integral(t, "acceleration", _Acceleration(), phases, weight, None)


def _power_slacks(t: Transcription, phases) -> list[tuple[PhaseVars, list[Var]]]:
    out = []
    act = t.mech.actuated_v
    for pv in _phases(t, phases, inputs=True):
        slacks = []
        for k in range(len(pv.tau)):
            p = t.problem.variable(f"{pv.label(k)}.positive_power", t.n_act, 0.0)
            sel = np.zeros((t.n_act, t.nv))
            sel[np.arange(t.n_act), act] = 1.0

            def above(p, tau, v, sel=sel):  # p ≥ τ ∘ q̇_act
                return p - tau * (sel @ v), [
                    np.eye(t.n_act),
                    -np.diag(sel @ v),
                    -tau[:, None] * sel,
                ]

            con = t.problem.constrain(
                f"{pv.label(k)}.positive_power",
                [p, pv.tau[k], pv.v[k]],
                t.n_act,
                above,
                0.0,
                np.inf,
                linear=(0, 2),
            )
            t.slacks.append((p, con))
            slacks.append(p)
        out.append((pv, slacks))
    return out


class _Sum:
    """``Σ_i w_i p_i`` of a sample's slacks (``scale``: the weights ``w``, one or per slack)."""

    def __init__(self, slacks: dict[str, list[Var]], scale: float | np.ndarray = 1.0):
        self.slacks, self.scale = slacks, scale

    def blocks(self, pv: PhaseVars) -> list[list[Var]]:
        return [[p] for p in self.slacks[pv.phase.name]]

    def __call__(self, p):
        w = np.broadcast_to(self.scale, p.shape)
        return float(np.sum(w * p)), [np.array(w)]


def positive_work(
    t: Transcription,
    weight: float = 1.0,
    per_distance: str | None = None,
    phases: Sequence[str] | None = None,
) -> None:
    """Minimize the actuators' positive work ``∫ Σ max(τ_i q̇_i, 0) dt`` [J].

    Exact, not smoothed: a slack ``p_i ≥ max(τ_i q̇_i, 0)`` per actuator and node, whose
    integral is minimized (at the optimum ``p_i`` equals the positive part).
    """
    slacks = {pv.phase.name: s for pv, s in _power_slacks(t, phases)}
    _integral(t, "positive_work", _Sum(slacks), list(slacks), weight, per_distance)


def _cylinders(t: Transcription, who: str) -> list[tuple[int, HydraulicCylinder]]:
    """The transcription's hydraulic actuators: ``(actuator index, cylinder)``, in order."""
    out = []
    for k, name in enumerate(t.mech.actuators):
        drive = t.mech.drives.get(name)
        if drive is not None and drive.cylinder is not None:
            out.append((k, drive.cylinder))
    if not out:
        raise InvalidInput(who, f"{t.mech.name} has no hydraulic cylinder (no drive to size)")
    return out


def hydraulic_supply(
    t: Transcription,
    pressure: float,
    weight: float = 1.0,
    phases: Sequence[str] | None = None,
) -> None:
    """Minimize the energy a constant-pressure supply spends, ``p_s ∫ Σ Q_i dt`` [J].

    The hydraulic sizing's supply energy (:func:`pinleg.analysis.size_actuators`) at a given
    supply pressure ``p_s = pressure`` [Pa]: ``Q_i`` is the flow into cylinder ``i``'s growing
    chamber, ``A_cap ẋ`` extending and ``A_ann |ẋ|`` retracting, exact through a slack
    ``s_i ≥ max(ẋ_i, −(A_ann/A_cap) ẋ_i)`` per cylinder and sample, the flow over the cap
    area (a speed [m/s], scaled like the velocities; at the optimum ``Q_i = A_cap s_i``).
    Every cylinder's loaded chamber stays within the supply pressure: its force bounds
    become ``−p_s A_ann ≤ F_i ≤ p_s A_cap`` where they were wider (at every sample, braking
    too: the sizing asks the supply only for the driving samples, so this is the
    conservative reading). The actuators without a cylinder are not costed.

    Raises:
        InvalidInput: A model without hydraulic cylinders, or ``pressure`` not positive.
    """
    if not (np.isfinite(pressure) and pressure > 0):
        raise InvalidInput("pressure", f"the supply pressure must be > 0 Pa, got {pressure}")
    cyl = _cylinders(t, "hydraulic_supply")
    index = np.array([k for k, _ in cyl])
    cap = np.array([c.cap_area for _, c in cyl])
    ann = np.array([c.annulus_area for _, c in cyl])
    sel = np.zeros((len(cyl), t.nv))
    sel[np.arange(len(cyl)), np.asarray(t.mech.actuated_v)[index]] = 1.0
    lo, hi = t.problem.bounds
    flows: dict[str, list[Var]] = {}
    for pv in _phases(t, phases, inputs=True):
        flows[pv.phase.name] = []
        for k in range(len(pv.tau)):
            tau = pv.tau[k]
            lower, upper = lo[tau.index].copy(), hi[tau.index].copy()
            lower[index] = np.maximum(lower[index], -pressure * ann)
            upper[index] = np.minimum(upper[index], pressure * cap)
            t.problem.set_bounds(tau, lower, upper)
            q = t.problem.variable(f"{pv.label(k)}.flow", len(cyl), 0.0)
            for side, ratio in (("extending", np.ones(len(cyl))), ("retracting", -ann / cap)):

                def above(q, v, ratio=ratio):  # Q/A_cap ≥ ẋ, and ≥ −(A_ann/A_cap) ẋ
                    return q - ratio * (sel @ v), [np.eye(len(cyl)), -ratio[:, None] * sel]

                con = t.problem.constrain(
                    f"{pv.label(k)}.flow_{side}",
                    [q, pv.v[k]],
                    len(cyl),
                    above,
                    0.0,
                    np.inf,
                    linear=(0, 1),
                )
                t.slacks.append((q, con))
            flows[pv.phase.name].append(q)
    _integral(t, "hydraulic_supply", _Sum(flows, pressure * cap), list(flows), weight, None)


def cost_of_transport(t: Transcription, joint: str, weight: float = 1.0) -> None:
    """Minimize the cost of transport, positive work over ``m g d``.

    ``d`` is the distance ``joint``'s coordinate covers over the gait.
    """
    mass = sum(inertia.mass for inertia in t.mech.model.inertias)
    g = float(np.linalg.norm(t.mech.model.gravity.linear))
    positive_work(t, weight / (mass * g), per_distance=joint)


def cone_rows(
    rows: dict[str, tuple[np.ndarray, np.ndarray]], foot: str, size: int, mu: float
) -> np.ndarray:
    """``A`` with ``A f ≥ 0`` the friction pyramid of ``foot`` on a force vector of ``size``.

    ``rows[foot]``: the foot's kept rows in the vector and their world axes. Rows: ``F_z``,
    then ``μ F_z ± F_t`` per tangential axis kept.
    """
    pos, axes = rows[foot]
    if 2 not in axes:
        raise InvalidInput("friction cone", f"foot {foot!r} has no normal (z) row")
    eye = np.eye(size)
    iz = pos[list(axes).index(2)]
    mat = [eye[iz]]
    for ax in (0, 1):
        if ax in axes:
            it = pos[list(axes).index(ax)]
            mat.extend(mu * eye[iz] + sign * eye[it] for sign in (1.0, -1.0))
    return np.array(mat)


def friction_cone(t: Transcription, mu: float, phases: Sequence[str] | None = None) -> None:
    """Unilateral normal force and the friction pyramid ``|F_t| ≤ μ F_z``.

    At every held foot and node, and on every impact impulse (world axes; ground normal
    ``+z``).
    """
    if not mu >= 0:
        raise InvalidInput("mu", f"need μ ≥ 0, got {mu}")

    def add(name: str, var: Var, rows: dict[str, tuple[np.ndarray, np.ndarray]]) -> None:
        for foot in rows:
            a = cone_rows(rows, foot, var.size, mu)
            t.problem.constrain(
                f"{name}.friction[{foot}]",
                [var],
                len(a),
                lambda f, a=a: (a @ f, [a]),
                0.0,
                np.inf,
                linear=(0,),
            )

    for pv in _phases(t, phases, inputs=True):
        for k, var in enumerate(pv.forces):
            add(pv.label(k), var, pv.foot_rows)
    for tag, (_, impulse, rows) in t.impacts.items():
        add(tag, impulse, rows)


def clearance(
    t: Transcription,
    phase: str,
    foot: str,
    height: float,
    floor: float = 0.0,
    ends: bool = False,
) -> None:
    """The foot stays above ``floor + height · 4 s (1 − s)`` at the interior samples [m].

    ``s = t/T``: ``floor`` at the ends, ``floor + height`` at mid-phase (``floor``: a round
    foot's radius, its centre's lowest height). ``ends``: the phase's first and last samples
    too (a flight phase that starts at an apex).
    """
    (pv,) = _phases(t, [phase])
    if foot not in t.mech.feet:
        raise UnknownName("foot", foot, t.mech.feet, t.mech.name)
    pts = Points(t.mech, [(foot_point(t.mech, foot), Point(0, pin.SE3.Identity()))], np.array([2]))
    for k in range(len(pv.q)) if ends else range(1, len(pv.q) - 1):
        s = pv.fractions[k]
        t.problem.constrain(
            f"{pv.label(k)}.clearance[{foot}]",
            [pv.q[k]],
            1,
            t.on_chart(lambda q: (pts.position(q), [pts.jacobian(q)])),
            floor + height * 4 * s * (1 - s),
            np.inf,
        )


def displacement(t: Transcription, joint: str, lower: float, upper: float | None = None) -> None:
    """The distance ``joint``'s coordinate covers over the gait lies in ``[lower, upper]``.

    ``upper`` defaults to ``lower``: a fixed step length [m or rad].
    """
    blocks, fn = distance_term(t, joint)

    def con(*args):
        d, grads = fn(*args)
        return np.atleast_1d(d), [np.atleast_2d(g) for g in grads]

    t.problem.constrain(
        f"displacement[{joint}]",
        blocks,
        1,
        con,
        lower,
        lower if upper is None else upper,
        linear=(0, 1),
    )


def average_speed(t: Transcription, joint: str, speed: float) -> None:
    """The gait's distance over its total duration equals ``speed`` [m/s]: ``d − v T = 0``."""
    blocks, fn = distance_term(t, joint)
    durations = [t.vars[p.name].duration for p in t.phases]
    nb = len(blocks)

    def con(*args):
        d, g = fn(*args[:nb])
        total = sum(a[0] for a in args[nb:])
        return np.array([d - speed * total]), [np.atleast_2d(x) for x in g] + [
            np.array([[-speed]]) for _ in durations
        ]

    t.problem.constrain(
        f"speed[{joint}]", blocks + durations, 1, con, linear=tuple(range(nb + len(durations)))
    )


_ONE = np.ones((1, 1))
_ONE.setflags(write=False)


@functools.lru_cache(maxsize=4096)
def _fourier_basis(terms: int, durations: bytes, s: float, phase: int):
    """What :func:`_fourier` needs of the durations alone, computed once per durations.

    The Hessian's evaluations change the coefficients far more often than the durations;
    the basis and the phase's derivatives do not change with the coefficients.
    Returns ``(T_g, ∂φ/∂T, ∂²φ/∂T², rows (5, 2·terms), scale (3,), d_c (3, 2·terms))``,
    read-only: ``rows[n] · c = ∂ⁿu/∂φⁿ``.
    """
    d = np.frombuffer(durations)
    n_t = len(d)
    total = float(d.sum())
    phi = (float(d[:phase].sum()) + s * d[phase]) / total
    d_phi = np.zeros(n_t)
    d_phi[:phase] = 1.0
    d_phi[phase] = s
    d_phi = d_phi / total - phi / total
    ones = np.ones(n_t)
    h_phi = -(np.outer(d_phi, ones) + np.outer(ones, d_phi)) / total
    w = 2 * np.pi * np.arange(1, terms + 1)
    sin, cos = np.sin(w * phi), np.cos(w * phi)
    # ∂ⁿu/∂φⁿ, n = 0..4: rows of the coefficients (a_i, b_i) pairs, row-major
    basis = np.empty((5, terms, 2))
    for n in range(5):  # d/dφ (sin, cos) = w (cos, −sin): the pair turns a quarter per order
        sign_s, sign_c = [(1, 1), (1, -1), (-1, -1), (-1, 1)][n % 4]
        basis[n, :, 0] = sign_s * w**n * (sin if n % 2 == 0 else cos)
        basis[n, :, 1] = sign_c * w**n * (cos if n % 2 == 0 else sin)
    rows = basis.reshape(5, -1)
    scale = np.array([1.0, 1.0 / total, 1.0 / total**2])
    d_c = rows[:3] * scale[:, None]
    for a in (d_phi, h_phi, rows, scale, d_c):
        a.setflags(write=False)
    return total, d_phi, h_phi, rows, scale, d_c


def _fourier(c: np.ndarray, dur: Sequence[np.ndarray], s: float, phase: int):
    """A Fourier motor motion at a sample: ``(u, u̇, ü)`` and their derivatives.

    Derivatives w.r.t. the coefficients ``(3, 2·terms)`` (row-major ``(a_i, b_i)`` pairs) and
    w.r.t. the phase durations ``(3, n_phases)``. The sample is at fraction ``s`` of phase
    ``phase``; the motion's period is the gait's, ``T_g = Σ T_p``, and its phase
    ``φ = (Σ_{p<phase} T_p + s T_phase) / T_g``.
    """
    d = np.concatenate(dur)
    total, d_phi, _, rows, scale, d_c = _fourier_basis(len(c), d.tobytes(), s, phase)
    u_n = rows[:4] @ np.ravel(c)
    vals = u_n[:3] * scale
    d_t = np.empty((3, len(d)))
    d_t[0] = u_n[1] * d_phi
    d_t[1] = u_n[2] * d_phi / total - u_n[1] / total**2
    d_t[2] = u_n[3] * d_phi / total**2 - 2 * u_n[2] / total**3
    return vals, d_c, d_t


def _fourier_jets(
    c: np.ndarray,
    dur: Sequence[np.ndarray],
    s: float,
    phase: int,
    n: int,
    offset: int,
    hessian: bool,
) -> tuple[Jet, Jet, Jet]:
    """``(u, u̇, ü)`` at a sample as jets over a term's ``n`` local variables.

    The coefficients and then the durations sit at ``offset`` in the term's variables.
    With ``y_k = U_k(φ) T_g⁻ᵏ`` (``U_k = ∂ᵏu/∂φᵏ``, linear in the coefficients):
    ``∂²y_k/∂c∂T = T_g⁻ᵏ R_{k+1} ∂φᵀ − k T_g⁻ᵏ⁻¹ R_k 1ᵀ`` and
    ``∂²y_k/∂T² = T_g⁻ᵏ (U_{k+2} ∂φ ∂φᵀ + U_{k+1} ∂²φ) − k T_g⁻ᵏ⁻¹ U_{k+1} (∂φ 1ᵀ + 1 ∂φᵀ)
    + k (k+1) T_g⁻ᵏ⁻² U_k 1 1ᵀ`` (the coefficient block is zero: ``u`` is linear in them).
    """
    d = np.concatenate(dur)
    n_t = len(d)
    total, d_phi, h_phi, rows, scale, d_c = _fourier_basis(len(c), d.tobytes(), s, phase)
    u_n = rows @ np.ravel(c)
    n_c = rows.shape[1]
    a, b = offset, offset + n_c  # coefficients [a, b), durations [b, b + n_t)
    ones = np.ones(n_t)
    out = []
    for k in range(3):
        g = np.zeros(n)
        g[a:b] = d_c[k]
        g_t = scale[k] * (u_n[k + 1] * d_phi - k * u_n[k] / total * ones)
        g[b : b + n_t] = g_t
        h = None
        if hessian:
            h = np.zeros((n, n))
            cross = scale[k] * (np.outer(rows[k + 1], d_phi) - k / total * np.outer(rows[k], ones))
            h[a:b, b : b + n_t] = cross
            h[b : b + n_t, a:b] = cross.T
            sym = np.outer(d_phi, ones)
            h[b : b + n_t, b : b + n_t] = scale[k] * (
                u_n[k + 2] * np.outer(d_phi, d_phi)
                + u_n[k + 1] * h_phi
                - k / total * u_n[k + 1] * (sym + sym.T)
                + k * (k + 1) / total**2 * u_n[k] * np.outer(ones, ones)
            )
        out.append(Jet(u_n[k] * scale[k], g, h))
    return out[0], out[1], out[2]


def _split(grad: np.ndarray, sizes: Sequence[int], rows: int = 0) -> list[np.ndarray]:
    """A gradient over a term's variables cut into its blocks' (``rows``: as ``(1, n)``)."""
    parts = np.split(grad, np.cumsum(sizes)[:-1])
    return [p.reshape(1, -1) for p in parts] if rows else parts


def _spring_row(spring, tau: float, u: float, ud: float, q: float, v: float) -> float:
    """The series elastic row ``τ − k (q₀ + u − q) − b (u̇ − q̇)`` [N or N·m].

    Zero when the spring carries the torque.
    """
    return tau - spring.stiffness * (spring.rest + u - q) - spring.damping * (ud - v)


def series_elastic(t: Transcription, actuator: str, terms: int = 5) -> Var:
    """Drive ``actuator`` through its series elastic spring from a Fourier motor motion.

    Remy et al.'s actuation (Eq. 5, 11): at every sample the actuator force is the spring's,
    ``τ = k (q₀ + u − q) + b (u̇ − q̇)``, with the motor position
    ``u(t) = Σ_i a_i sin(2π i t/T_g) + b_i cos(2π i t/T_g)`` over the gait's period ``T_g``
    (the sum of its phase durations: the motion repeats with the gait). The spring comes
    from the description (:attr:`Mechanism.drives`).

    Returns:
        The coefficients' block ``(terms, 2)``: column 0 the ``a_i``, column 1 the ``b_i``
        [m or rad] (for guesses, bounds and costs).

    Raises:
        UnknownName: An actuator the robot does not have.
        InvalidInput: An actuator without a series elastic spring, or ``terms < 1``.
    """
    mech = t.mech
    if actuator not in mech.actuators:
        raise UnknownName("actuator", actuator, list(mech.actuators), mech.name)
    drive = mech.drives.get(actuator)
    if drive is None or drive.spring is None:
        raise InvalidInput(
            "series_elastic",
            f"actuator {actuator!r} has no <pinleg:series_elastic> in the description",
        )
    if terms < 1:
        raise InvalidInput("terms", f"need at least one Fourier term, got {terms}")
    spring = drive.spring
    i_act = mech.actuator_index(actuator)
    jq, jv = int(mech.actuated_q[i_act]), int(mech.actuated_v[i_act])
    coeffs = t.problem.variable(f"{actuator}.fourier", (terms, 2))
    t.motions[actuator] = coeffs
    durations = [t.vars[p.name].duration for p in t.phases]
    k_s, b_s = spring.stiffness, spring.damping
    offset = t.nq + t.nv + t.n_act  # the coefficients' place in a sample's variables
    n_local = offset + coeffs.size + len(durations)
    for p_index, pv in enumerate(_phases(t, None, inputs=True)):
        for k in range(len(pv.q)):
            s = float(pv.fractions[k])

            def con(q, v, tau, c, *dur, s=s, p_index=p_index):
                (u, ud, _), d_c, d_t = _fourier(c, dur, s, p_index)
                val = _spring_row(spring, tau[i_act], u, ud, q[jq], v[jv])
                d_q = np.zeros((1, t.nq))
                d_q[0, jq] = k_s
                d_v = np.zeros((1, t.nv))
                d_v[0, jv] = b_s
                d_tau = np.zeros((1, t.n_act))
                d_tau[0, i_act] = 1.0
                d_coeffs = -(k_s * d_c[0] + b_s * d_c[1])[None]
                d_dur = -(k_s * d_t[0] + b_s * d_t[1])
                return np.array([val]), [
                    d_q,
                    d_v,
                    d_tau,
                    d_coeffs,
                    *[np.array([[x]]) for x in d_dur],
                ]

            def hess(lam, q, v, tau, c, *dur, s=s, p_index=p_index):
                # affine in (q, v, τ): only the motor's u and u̇ curve
                u, ud, _ = _fourier_jets(c, dur, s, p_index, n_local, offset, True)
                return -lam[0] * (k_s * u.hessian + b_s * ud.hessian)

            t.problem.constrain(
                f"{pv.label(k)}.series_elastic[{actuator}]",
                # jointly affine in (q, v, τ) once the rest is fixed; the rest's exact
                # second derivatives from the motor motion's jets
                [pv.q[k], pv.v[k], pv.tau[k], coeffs, *durations],
                1,
                con,
                linear=(0, 1, 2),
                hessian=hess,
            )
    return coeffs


def guess_motion(t: Transcription, actuator: str) -> np.ndarray:
    """Guess ``actuator``'s Fourier coefficients from the guessed motion and torques.

    The least-squares coefficients of the motor motion ``u`` that makes the spring carry the
    guessed torque at every sample, ``k (q₀ + u − q) ≈ τ`` (the damper left out: the guess
    has no motor speed yet). Sets the guess and returns it, ``(terms, 2)``; a guess of the
    robot's motion alone (torques zero) gives the motor that follows the joint.

    Raises:
        InvalidInput: ``actuator`` has no Fourier motion (:func:`series_elastic` first).
    """
    coeffs = _motion(t, actuator, "guess_motion")
    drive = t.mech.drives[actuator]
    assert drive.spring is not None  # series_elastic refused it otherwise
    spring = drive.spring
    i_act = t.mech.actuator_index(actuator)
    jq = int(t.mech.actuated_q[i_act])
    p = t.problem
    durations = [p.value(p.guess, t.vars[ph.name].duration) for ph in t.phases]
    d = np.concatenate(durations)
    rows, target = [], []
    for p_index, pv in enumerate(_phases(t, None, inputs=True)):
        for k in range(len(pv.q)):
            _, _, _, basis, _, _ = _fourier_basis(
                coeffs.shape[0], d.tobytes(), float(pv.fractions[k]), p_index
            )
            q = p.value(p.guess, pv.q[k])
            tau = p.value(p.guess, pv.tau[k])
            rows.append(basis[0])
            target.append(q[jq] - spring.rest + tau[i_act] / spring.stiffness)
    c = np.linalg.lstsq(np.array(rows), np.array(target), rcond=None)[0].reshape(coeffs.shape)
    p.set_guess(coeffs, c)
    return c


def guess_torques(t: Transcription, actuator: str) -> None:
    """Guess ``actuator``'s torque at every sample as its spring's at the guess.

    ``τ = k (q₀ + u − q) + b (u̇ − q̇)`` from the guessed motion and motor coefficients
    (after :func:`series_elastic`, and :func:`guess_motion` if the coefficients are not
    guessed otherwise): the guess then satisfies the spring rows.
    """
    coeffs = _motion(t, actuator, "guess_torques")
    drive = t.mech.drives[actuator]
    assert drive.spring is not None
    spring = drive.spring
    i_act = t.mech.actuator_index(actuator)
    jq, jv = int(t.mech.actuated_q[i_act]), int(t.mech.actuated_v[i_act])
    p = t.problem
    c = p.value(p.guess, coeffs).reshape(coeffs.shape)
    durations = [p.value(p.guess, t.vars[ph.name].duration) for ph in t.phases]
    for p_index, pv in enumerate(_phases(t, None, inputs=True)):
        for k in range(len(pv.q)):
            (u, ud, _), _, _ = _fourier(c, durations, float(pv.fractions[k]), p_index)
            q, v = p.value(p.guess, pv.q[k]), p.value(p.guess, pv.v[k])
            tau = p.value(p.guess, pv.tau[k]).copy()
            tau[i_act] = tau[i_act] - _spring_row(spring, tau[i_act], u, ud, q[jq], v[jv])
            p.set_guess(pv.tau[k], tau)


def guess_slacks(t: Transcription) -> None:
    """Guess every positive-part slack ``p ≥ max(P, 0)`` at its lower edge, at the guess.

    The slacks start at zero otherwise: wherever the guessed power is positive, the start
    violates ``p ≥ P`` by the power itself (call after the other variables' guesses).
    """
    p = t.problem
    edges: dict[str, tuple[Var, np.ndarray]] = {}  # a slack above several rows: the highest
    for slack, con in t.slacks:
        val = np.atleast_1d(con.fn(*p._args(p.guess, con.blocks))[0])
        edge = p.value(p.guess, slack) - val
        if slack.name in edges:
            edge = np.maximum(edge, edges[slack.name][1])
        edges[slack.name] = (slack, edge)
    for slack, edge in edges.values():
        p.set_guess(slack, np.maximum(edge, 0.0))


def _motion(t: Transcription, actuator: str, who: str) -> Var:
    """The Fourier coefficients of ``actuator``'s motor (refused before :func:`series_elastic`)."""
    if actuator not in t.motions:
        raise InvalidInput(
            who, f"actuator {actuator!r} has no Fourier motion: call series_elastic first"
        )
    return t.motions[actuator]


#: Remy et al.'s motor costs: thermal losses (Eq. 15), positive mechanical work (Eq. 19) and
#: positive electrical work (Eq. 20).
MOTOR_COSTS = ("loss", "mech", "el")


def motor_cost(
    t: Transcription,
    actuator: str,
    kind: str,
    motor: DCMotor | None = None,
    max_speed: Var | None = None,
    weight: float = 1.0,
) -> None:
    """Minimize a motor cost of a series elastic actuator (after :func:`series_elastic`).

    With the spring force ``F_l = τ``, the motor's force ``F_mot = F_l + ü j_unsc/u̇_max²``
    (Eq. 9) and speed ``u̇``:

    * ``"loss"``: ``∫ F_mot² u̇_max²/P_max dt``, the copper losses (Eq. 15);
    * ``"mech"``: ``∫ max(F_l u̇, 0) dt``, positive mechanical work (Eq. 19);
    * ``"el"``: ``∫ max(F_mot u̇ + P_loss, 0) dt``, positive electrical work (Eq. 20).

    Each is an energy [J, or m₀ g l₀ in normalized units]. Positive parts are exact, through
    slacks ``p ≥ 0, p ≥ P`` per sample.

    Args:
        t: The transcription.
        actuator: An actuator driven by :func:`series_elastic`.
        kind: One of :data:`MOTOR_COSTS`.
        motor: The motor (default: the description's ``<pinleg:dc_motor>``).
        max_speed: A one-variable block for the transmission ``u̇_max`` (Remy et al. (2012) optimizes
            it for ``c_loss``); default the motor's.
        weight: Weight in the objective.
    """
    if kind not in MOTOR_COSTS:
        raise InvalidInput("kind", f"one of {MOTOR_COSTS}, got {kind!r}")
    coeffs = _motion(t, actuator, "motor_cost")
    if motor is None:
        drive = t.mech.drives.get(actuator)
        motor = drive.motor if drive is not None else None
    if motor is None and kind != "mech":
        raise InvalidInput("motor", f"actuator {actuator!r} has no motor model: pass one")
    i_act = t.mech.actuator_index(actuator)
    durations = [t.vars[p.name].duration for p in t.phases]
    n_t = len(durations)
    speed_blocks = [max_speed] if max_speed is not None else []

    n_c = coeffs.size
    sizes = [t.n_act, n_c, *[1] * n_t, *([1] if max_speed is not None else [])]
    n_p = sum(sizes)

    def power(tau, c, *rest, s, phase, offset, second) -> Jet:
        """The sample's integrand ``P`` as a jet over the term's variables.

        The power's blocks sit at ``offset`` in them (after a slack); ``second``: with the
        Hessian.
        """
        n = offset + n_p
        _, ud, udd = _fourier_jets(c, rest[:n_t], s, phase, n, offset + t.n_act, second)
        f_l = Jet.variable(tau[i_act], offset + i_act, n, second)
        if kind == "mech":
            return f_l * ud
        assert motor is not None
        vmax: Jet | float = motor.max_speed
        if max_speed is not None:
            vmax = Jet.variable(rest[n_t][0], n - 1, n, second)
        f_m = f_l + udd * (motor.inertia / vmax**2)
        loss = f_m * f_m * (vmax**2 / motor.peak_power)
        return loss if kind == "loss" else f_m * ud + loss

    _motor_samples(
        t,
        f"{kind}[{actuator}]",
        kind == "loss",
        [coeffs, *durations, *speed_blocks],
        sizes,
        power,
        weight,
    )


def _motor_samples(
    t: Transcription,
    label: str,
    integrand: bool,
    shared: list[Var],
    sizes: list[int],
    power: Callable[..., Jet],
    weight: float,
) -> None:
    """Each sample's share of a motor cost: ``∫ P dt`` (``integrand``) or ``∫ max(P, 0) dt``.

    ``power(tau, *shared, s=, phase=, offset=, second=)`` is the sample's ``P`` as a jet;
    ``shared`` the blocks after the sample's torques (the coefficients, the durations, the
    transmission if free); ``sizes`` every block's size, the torques' first.
    """
    n_p, n_c = sum(sizes), sizes[1]
    for p_index, pv in enumerate(_phases(t, None, inputs=True)):
        for k in range(len(pv.q)):
            w = float(pv.weights[k])
            blocks = [pv.tau[k], *shared]
            fn = functools.partial(power, s=float(pv.fractions[k]), phase=p_index)
            if integrand:

                def energy(args, second, fn=fn, w=w, p_index=p_index) -> Jet:
                    """``w T_phase P``: the sample's share of the phase's integral."""
                    dur = Jet.variable(args[2 + p_index][0], t.n_act + n_c + p_index, n_p, second)
                    return fn(*args, offset=0, second=second) * dur * w

                def cost(*args, energy=energy):
                    e = energy(args, False)
                    return e.value, _split(e.grad, sizes)

                def cost_hessian(factor, *args, energy=energy):
                    return factor * energy(args, True).hessian

                t.problem.minimize(
                    f"{pv.label(k)}.{label}", blocks, cost, weight, hessian=cost_hessian
                )
                continue
            slack = t.problem.variable(f"{pv.label(k)}.{label}", 1, 0.0)

            def above(p, *args, fn=fn):
                power_ = fn(*args, offset=1, second=False)
                grad = -power_.grad
                grad[0] = 1.0
                return p - power_.value, _split(grad, [1, *sizes], rows=1)

            def above_hessian(lam, p, *args, fn=fn):
                return -lam[0] * fn(*args, offset=1, second=True).hessian

            con = t.problem.constrain(
                f"{pv.label(k)}.{label}",
                [slack, *blocks],
                1,
                above,
                0.0,
                np.inf,
                linear=(0,),
                hessian=above_hessian,
            )
            t.slacks.append((slack, con))

            def integral(p, dur, w=w):
                return w * dur[0] * p[0], [np.array([w * dur[0]]), np.array([w * p[0]])]

            t.problem.minimize(
                f"{pv.label(k)}.{label.split('[')[0]}", [slack, pv.duration], integral, weight
            )


def motor_limits(
    t: Transcription, actuator: str, scaling: MotorScaling, scale: Var, max_speed: Var
) -> None:
    """A series elastic actuator's motor within its limits (Eq. 8), sized by ``ρ_mot``.

    The motor is ``scaling.motor(ρ, u̇_max)`` (:class:`~pinleg.model.drives.MotorScaling`:
    ``P_max``, ``j_unsc`` and ``c_lim`` as powers of ``ρ``); at every sample
    ``|F_mot| ≤ c_lim P_max/u̇_max`` and ``|u̇| ≤ u̇_max (1 − c_lim)``, with
    ``F_mot = τ + ü j_unsc/u̇_max²`` (Eq. 9). Minimizing the one-variable block ``scale``
    is Remy et al.'s ``c_peak = ρ_mot`` (Eq. 21).

    Args:
        t: The transcription (after :func:`series_elastic` for ``actuator``).
        actuator: The actuator.
        scaling: The motor laws, in the transcription's units.
        scale: ``ρ_mot``, a one-variable block (bound it above zero).
        max_speed: ``u̇_max``, a one-variable block (bound it above zero).
    """
    coeffs = _motion(t, actuator, "motor_limits")
    i_act = t.mech.actuator_index(actuator)
    durations = [t.vars[p.name].duration for p in t.phases]
    n_t = len(durations)
    (ap, ep), (aj, ej), (ac, ec) = scaling.power, scaling.inertia, scaling.loss_limit

    n_c = coeffs.size
    sizes = [t.n_act, n_c, *[1] * n_t, 1, 1]
    n = sum(sizes)

    def rows(tau, c, *rest, s, phase, second) -> list[Jet]:
        """The four rows ``f_lim ∓ F_mot, s_lim ∓ u̇`` as jets over the term's variables."""
        _, ud, udd = _fourier_jets(c, rest[:n_t], s, phase, n, t.n_act, second)
        rho = Jet.variable(rest[n_t][0], n - 2, n, second)
        vmax = Jet.variable(rest[n_t + 1][0], n - 1, n, second)
        c_lim = rho**ec * ac
        f_lim = c_lim * ap * rho**ep / vmax
        s_lim = vmax * (1.0 - c_lim)
        f_m = Jet.variable(tau[i_act], i_act, n, second) + udd * (rho**ej * aj) / vmax**2
        return [f_lim - f_m, f_lim + f_m, s_lim - ud, s_lim + ud]

    def limits(*args, s, phase):
        r = rows(*args, s=s, phase=phase, second=False)
        jac = np.vstack([x.grad for x in r])
        return np.array([x.value for x in r]), np.split(jac, np.cumsum(sizes)[:-1], axis=1)

    def hessian(lam, *args, s, phase):
        r = rows(*args, s=s, phase=phase, second=True)
        return sum(m * x.hessian for m, x in zip(lam, r, strict=True))

    for p_index, pv in enumerate(_phases(t, None, inputs=True)):
        for k in range(len(pv.q)):
            at = {"s": float(pv.fractions[k]), "phase": p_index}
            t.problem.constrain(
                f"{pv.label(k)}.motor_limits[{actuator}]",
                [pv.tau[k], coeffs, *durations, scale, max_speed],
                4,
                functools.partial(limits, **at),
                0.0,
                np.inf,
                linear=(0,),
                hessian=functools.partial(hessian, **at),
            )
