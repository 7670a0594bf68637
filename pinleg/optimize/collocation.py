"""Direct collocation of a gait: phases of constrained dynamics joined by resets.

A gait is a sequence of :class:`Phase` s (the feet each holds) joined by :class:`ImpactJoin` s or
continuity, optionally closed into a cycle (``cycle=``, up to ``free`` coordinates). Each phase has
``N`` intervals of equal length ``T/N``; ``T`` is a decision variable within the phase's
bounds.

**Dynamics: the full constrained equations, not a reduced form.** At every node

    rnea(q, v, a) = Sᵀ τ + J_cᵀ μ,    φ_c(q) = 0,    J_c v = 0,    J_c a + J̇_c v = 0,

where ``c`` stacks the loop closures and the held feet (foot position ``p(q) = anchor``,
an anchor per foot and phase), ``μ`` are the loop and foot forces (world axes). This keeps
the loops exact at every node (residual at IPOPT's tolerance) and gives the foot forces as
variables, so friction cones are linear constraints. The reduced form in independent
coordinates would need the derivative of the dependent-coordinate map, which changes branch
and conditioning across a leg's workspace; the full form needs only Pinocchio's RNEA and
kinematics derivatives (:mod:`pinleg.optimize.derivatives`).

**Integration: trapezoidal or Hermite–Simpson, with Posa's projection.** Trapezoidal
(``method="trapezoidal"``, second order) between nodes:

    q₊ = q + h/2 (v + v₊) + J_c(q₊)ᵀ γ_q,    v₊ = v + h/2 (a + a₊) + J_c(q₊)ᵀ γ_v,

where ``γ`` are extra variables (Posa, Cantu, Tedrake 2016): without them the position,
velocity and acceleration constraints at every node over-determine the discretized motion;
with them the count is right and ``γ = O(h³)``.

Hermite–Simpson (``method="hermite-simpson"``, fourth order, separated form) adds a
midpoint ``c`` to every interval with its own ``q, v, a, τ, μ`` and the full node
constraints (equations of motion and all three constraint levels, so the midpoint is on the
closed loops too). The midpoint is the cubic Hermite interpolant of the nodes, and the
interval's update is Simpson's rule, each corrected the same way:

    q_c = (q + q₊)/2 + h/8 (v − v₊) + J_c(q_c)ᵀ γ_qc,  q₊ = q + h/6 (v + 4 v_c + v₊) + J_c(q₊)ᵀ γ_q,
    v_c = (v + v₊)/2 + h/8 (a − a₊) + J_c(q_c)ᵀ γ_vc,  v₊ = v + h/6 (a + 4 a_c + a₊) + J_c(q₊)ᵀ γ_v.

The midpoint's constraints fix its ``γ_c`` as the node's fix ``γ``, so the count stays
square. Midpoints are samples like nodes: a phase's variable lists hold ``2N + 1`` samples
in time order (node ``k`` at ``2k``), :attr:`PhaseVars.fractions` gives their times as
fractions of ``T`` and :attr:`PhaseVars.weights` the quadrature (Simpson) weights that the
cost terms integrate with.

Redundant constraint rows (a planar loop closed by a point, a planar robot's out-of-plane foot
row) are dropped once per phase at the mechanism's reference posture by a pivoted QR of
``J_cᵀ``, so every multiplier is determined.

**Configurations on the Lie group.** A model with a free-flyer or ball joint (a quaternion)
or an unbounded revolute joint (a unit circle point) has ``nq > nv``. Its ``q`` variables are
the raw coordinates (``nq`` per sample) with one unit-norm row per quaternion or circle; every
function of ``q`` is evaluated at the normalized configuration and its tangent derivatives
are chained to the raw coordinates (:class:`pinleg.optimize.manifold.Chart`); the rules'
``q₊ − q`` become ``pin.difference(q, q₊)`` (the Hermite midpoint ``q_c − (q + q₊)/2`` becomes
``(q ⊖ q_c) − ½ (q ⊖ q₊)``), and the joins compare configurations by the same difference,
with a free-flyer's linear rows its world displacement (so ``free=["root_joint:x"]`` frees
the base's world ``x``). The rules' and the dynamics rows' second derivatives are then
assembled term by term: each part (RNEA, the configurations' differences, the contact rows)
by differences of its own exact gradient, the cross terms in closed form. A relabelling is
then a pair ``(R_q, R_v)`` on the raw coordinates and the velocities
(:func:`pinleg.dynamics.mirror_relabel`: a left-right mirror of the base). On a rotating
base Hermite–Simpson's ``q`` is second order only: the rule adds the samples' body velocities
in the tangent space, which do not commute. Mimic joints are evaluated on the model's
:class:`~pinleg.model.mimic.Expansion`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import get_args

import numpy as np
import pinocchio as pin
import scipy.linalg

from pinleg._api import keyword_only
from pinleg.dynamics.forward import RollingContact
from pinleg.dynamics.impact import impact
from pinleg.exceptions import InvalidInput, LoopNotClosed, UnknownName, UnsupportedModel
from pinleg.model.mechanism import Mechanism
from pinleg.numerics.linalg import RANK_RTOL
from pinleg.optimize.derivatives import (
    Point,
    Points,
    RneaDerivatives,
    foot_point,
    loop_points,
)
from pinleg.optimize.manifold import Chart
from pinleg.optimize.nlp import Constraint, Problem, Var
from pinleg.types import CollocationMethod, DefectHessian, check_choice


@dataclass(frozen=True)
class Phase:
    """A phase of a gait.

    Attributes:
        name: Unique name (``"stance"``).
        contacts: Feet held on the ground (no slip) during the phase.
        nodes: Number of intervals ``N``.
        duration: ``(lower, upper)`` bounds on the phase duration ``T`` [s], or one value.
        guess: Initial guess of ``T`` [s]; the middle of the bounds by default.
    """

    name: str
    contacts: tuple[str, ...] = ()
    nodes: int = 20
    duration: float | tuple[float, float] = (0.05, 5.0)
    guess: float | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "contacts", tuple(self.contacts))
        if self.nodes < 1:
            raise InvalidInput("nodes", f"phase {self.name!r} needs at least one interval")

    @property
    def bounds(self) -> tuple[float, float]:
        """``(lower, upper)`` duration bounds [s]."""
        d = self.duration
        lo, hi = (d, d) if isinstance(d, int | float) else d
        if not 0 < lo <= hi:
            raise InvalidInput("duration", f"phase {self.name!r}: need 0 < lower ≤ upper")
        return float(lo), float(hi)


@dataclass(frozen=True)
class ImpactJoin:
    """A perfectly inelastic impact, then an optional relabelling.

    Attributes:
        feet: The feet on the ground just after the impact, named as before the relabelling
            (the striking feet and any that stay down); after the relabelling they must be the
            feet the next phase holds.
        relabel: ``R`` (``(nv, nv)``, see :func:`pinleg.dynamics.relabel_matrix`): the next
            phase starts at ``q = R q⁻``, ``v = R v⁺``; identity by default. A model with
            quaternion or circle coordinates takes the pair ``(R_q, R_v)`` (raw coordinates
            ``(nq, nq)``, velocities ``(nv, nv)``; :func:`pinleg.dynamics.mirror_relabel`).
    """

    feet: tuple[str, ...]
    relabel: np.ndarray | tuple[np.ndarray, np.ndarray] | None = None


@dataclass
class PhaseVars:
    """The decision variables of one phase (one entry per node)."""

    phase: Phase
    duration: Var
    q: list[Var] = field(default_factory=list)
    v: list[Var] = field(default_factory=list)
    a: list[Var] = field(default_factory=list)
    tau: list[Var] = field(default_factory=list)
    forces: list[Var] = field(default_factory=list)
    anchors: Var | None = None
    #: For each held foot, the positions of its kept axes in ``forces`` and the axes.
    foot_rows: dict[str, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)
    #: Each sample's time as a fraction of the phase duration (nodes, and midpoints under
    #: Hermite–Simpson), increasing from 0 to 1.
    fractions: np.ndarray = field(default_factory=lambda: np.zeros(0))
    #: Quadrature weights of the samples: ``∫ f dt ≈ T Σ_k weights[k] f_k``.
    weights: np.ndarray = field(default_factory=lambda: np.zeros(0))

    def label(self, k: int) -> str:
        """Sample ``k``'s name: ``"stance[3]"`` for a node, ``"stance[2.5]"`` for a midpoint."""
        per = (len(self.fractions) - 1) // self.phase.nodes
        return f"{self.phase.name}[{k // per}{'.5' if k % per else ''}]"


#: The transcription methods: integration rule between nodes.
METHODS = get_args(CollocationMethod)


def _samples(method: str, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Sample times (fractions of ``T``) and quadrature weights of ``n`` intervals."""
    if method == "trapezoidal":
        w = np.full(n + 1, 1.0 / n)
        w[0] = w[-1] = 0.5 / n
        return np.linspace(0.0, 1.0, n + 1), w
    w = np.zeros(2 * n + 1)
    w[0:-1:2] += 1.0 / (6 * n)
    w[1::2] = 4.0 / (6 * n)
    w[2::2] += 1.0 / (6 * n)
    return np.linspace(0.0, 1.0, 2 * n + 1), w


def _independent(jac: np.ndarray) -> np.ndarray:
    """Rows of ``jac`` that span its row space (pivoted QR of ``jacᵀ``), sorted."""
    if len(jac) == 0:
        return np.zeros(0, dtype=int)
    _, r, piv = scipy.linalg.qr(jac.T, pivoting=True, mode="economic")
    diag = np.abs(np.diag(r))
    rank = int(np.sum(diag > RANK_RTOL * max(diag.max(initial=0.0), 1.0)))
    return np.sort(piv[:rank])


# The integration rules as defects ``Σ (c + d h) x`` over terms ``(x, c, d)`` (``ẋ = y``).
def _check_planar(mech: Mechanism, foot: str) -> None:
    """Refuse a rolling foot whose frame leaves the x-z plane (its roll is about y only)."""
    model = mech.model
    data = model.createData()
    frame = model.getFrameId(foot)
    jac = pin.computeFrameJacobian(model, data, mech.q0, frame, pin.LOCAL_WORLD_ALIGNED)
    if np.abs(jac[[1, 3, 5]]).max() > 1e-12:
        raise UnsupportedModel(
            mech.name, "a rolling foot", f"foot {foot!r} does not move in the x-z plane alone"
        )


def _trapezoidal(x0: Var, x1: Var, y0: Var, y1: Var) -> list[tuple[Var, float, float]]:
    """``x₁ − x₀ − h/2 (y₀ + y₁)``."""
    return [(x1, 1.0, 0.0), (x0, -1.0, 0.0), (y0, 0.0, -0.5), (y1, 0.0, -0.5)]


def _hermite(xc: Var, x0: Var, x1: Var, y0: Var, y1: Var) -> list[tuple[Var, float, float]]:
    """``x_c − (x₀ + x₁)/2 − h/8 (y₀ − y₁)``: the cubic Hermite interpolant's midpoint."""
    return [(xc, 1.0, 0.0), (x0, -0.5, 0.0), (x1, -0.5, 0.0), (y0, 0.0, -1 / 8), (y1, 0.0, 1 / 8)]


def _simpson(x0: Var, x1: Var, y0: Var, yc: Var, y1: Var) -> list[tuple[Var, float, float]]:
    """``x₁ − x₀ − h/6 (y₀ + 4 y_c + y₁)``."""
    w = -1 / 6
    return [(x1, 1.0, 0.0), (x0, -1.0, 0.0), (y0, 0.0, w), (yc, 0.0, 4 * w), (y1, 0.0, w)]


class Transcription:
    """A gait transcribed into a :class:`~pinleg.optimize.nlp.Problem`.

    Build it, add costs and constraints (:mod:`pinleg.optimize.terms`), then
    :func:`pinleg.optimize.solve` ``(t.problem)``. Bounds from the robot file are applied:
    actuator efforts on ``τ``, joint limits on ``q``, velocity limits on ``v``.

    Args:
        mech: The mechanism (a free-flyer, ball or unbounded joint's coordinates on their
            group, mimic joints through the model's expansion; see the module).
        phases: The phases in order.
        joins: What joins phase ``i`` to ``i + 1``: an :class:`ImpactJoin` or ``None`` (the
            state is continuous); ``len(phases) − 1`` entries.
        cycle: What joins the last phase to the first: an :class:`ImpactJoin`, ``"continuous"``
            or ``None`` (an open gait).
        free: Coordinates the cycle does not repeat (``"base_x"``: the gait moves on; a
            free-flyer's world axis as ``"root_joint:x"``, ``":y"`` or ``":z"``).
        method: ``"trapezoidal"`` or ``"hermite-simpson"`` (see the module).
        rolling: Round feet ``{foot: radius}`` [m] that roll without slipping on the level
            ground about the world ``y`` axis (Remy et al.'s Eq. 2, planar models in x-z): the
            foot's frame is the centre, held ``radius`` above the ground, and its x row is
            the contact point's (:class:`~pinleg.optimize.derivatives.Point`); forces are
            the ground's at the contact point, impacts stop that point (Eq. 4).
        hessian: The collocation defects' second derivatives for IPOPT: ``"exact"`` (closed
            form; the loop and contact rows' curvature in ``q`` by differences of their exact
            Jacobian), or ``"differences"`` (forward differences of the defects' exact
            Jacobians; several times the cost per iteration). Both agree to about 1e-7; on
            a problem where IPOPT's path is that sensitive they may take different numbers
            of iterations to the same optimum. A model with quaternion or circle coordinates
            takes the term-wise Hessian of the module's last paragraph (its rules are not
            linear in ``q``), whatever this option.

    Raises:
        UnknownName: A rolling foot the robot does not have.
        UnsupportedModel: A rolling foot that does not move in the x-z plane.
        InvalidInput: A relabelling of the wrong shape (one matrix for ``nq ≠ nv``).
    """

    @keyword_only
    def __init__(
        self,
        mech: Mechanism,
        phases: Sequence[Phase],
        *,
        joins: Sequence[ImpactJoin | None] = (),
        cycle: ImpactJoin | str | None = None,
        free: Sequence[str] = (),
        method: CollocationMethod = "trapezoidal",
        rolling: Mapping[str, float] | None = None,
        hessian: DefectHessian = "exact",
    ):
        #: The raw-coordinate chart of the configuration (the identity for flat models).
        self.chart = Chart(mech.model, mech.name)
        self.rolling = dict(rolling or {})
        for foot, radius in self.rolling.items():
            if foot not in mech.feet:
                raise UnknownName("foot", foot, mech.feet, mech.name)
            if not (np.isfinite(radius) and radius > 0):
                raise InvalidInput("rolling", f"radius of {foot!r} must be > 0, got {radius}")
            _check_planar(mech, foot)
        check_choice("method", method, CollocationMethod)
        check_choice("hessian", hessian, DefectHessian)
        self.hessian: str = hessian
        self.method: str = method  # subclasses name their own scheme
        if not phases:
            raise InvalidInput("phases", "need at least one phase")
        if len(joins) != len(phases) - 1:
            raise InvalidInput("joins", f"{len(phases)} phases need {len(phases) - 1} joins")
        if not (cycle is None or cycle == "continuous" or isinstance(cycle, ImpactJoin)):
            raise InvalidInput("cycle", f"None, 'continuous' or an ImpactJoin, got {cycle!r}")
        names = [p.name for p in phases]
        if len(set(names)) != len(names):
            raise InvalidInput("phases", f"names must be unique, got {names}")
        self.mech, self.phases = mech, list(phases)
        self.problem = Problem()
        self.dynamics = RneaDerivatives(mech)
        self.nq, self.nv, self.n_act = mech.nq, mech.nv, mech.n_act
        self.selection = np.zeros((self.nv, self.n_act))
        self.selection[mech.actuated_v, np.arange(self.n_act)] = 1.0
        self._loops = loop_points(mech)
        self.impacts: dict[str, tuple[Var, Var, dict]] = {}
        self._before_impact: dict[str, str] = {}  # impact tag -> the phase it ends
        self._impact_points: dict[str, Points] = {}  # impact tag -> its rows (loops, feet)
        self._phase_points: dict[str, Points] = {}  # phase -> its held rows (loops, feet)
        #: Fourier motor motions by actuator (:func:`pinleg.optimize.terms.series_elastic`).
        self.motions: dict[str, Var] = {}
        #: Positive-part slacks ``p ≥ P`` (:func:`~pinleg.optimize.terms.guess_slacks`).
        self.slacks: list[tuple[Var, Constraint]] = []
        self.vars: dict[str, PhaseVars] = {}
        self._q_names: set[str] = set()  # the configuration blocks (raw coordinates)
        self._declare()
        self._free = self._coordinates(free)
        # how each phase is entered: None (the gait's start), "continuous" or an ImpactJoin
        entries: list[ImpactJoin | str | None] = [
            cycle,
            *["continuous" if j is None else j for j in joins],
        ]
        previous: list[Phase | None] = [
            self.phases[-1] if cycle is not None else None,
            *self.phases[:-1],
        ]
        for ph, entry, prev in zip(self.phases, entries, previous, strict=True):
            self._add_phase(ph, entry, prev)
        pairs = list(zip(self.phases[:-1], self.phases[1:], strict=True))
        if cycle is not None:
            pairs.append((self.phases[-1], self.phases[0]))
        for (pa, pb), entry in zip(pairs, [*entries[1:], entries[0]], strict=False):
            a, b = self.vars[pa.name], self.vars[pb.name]
            free_here = self._free if (pb is self.phases[0] and cycle is not None) else []
            tag = f"{pa.name}->{pb.name}" if pb is not self.phases[0] else "cycle"
            if entry == "continuous":
                self._continuity(tag, a, b, free_here)
            elif isinstance(entry, ImpactJoin):
                self._impact(tag, a, b, entry, free_here)

    def _declare(self) -> None:
        """Blocks a subclass needs before its phases (none here)."""

    def _joint(self, name: str) -> tuple[int, int | None]:
        """``(joint id, world axis)`` of ``"joint"`` or a free-flyer's ``"joint:x|y|z"``."""
        model = self.mech.model
        joint, _, axis = name.partition(":")
        if not model.existJointName(joint):
            raise UnknownName("joint", joint, list(model.names)[1:], self.mech.name)
        jid = model.getJointId(joint)
        if not axis:
            return jid, None
        if "FreeFlyer" not in model.joints[jid].shortname() or axis not in ("x", "y", "z"):
            raise InvalidInput(
                "coordinate",
                f"{name!r}: an axis ':x', ':y' or ':z' names a free-flyer's world translation",
            )
        return jid, "xyz".index(axis)

    def _coordinates(self, joints: Sequence[str]) -> list[int]:
        """The tangent (join-row) indices of named joints or free-flyer world axes."""
        model = self.mech.model
        idx: list[int] = []
        for name in joints:
            jid, axis = self._joint(name)
            j = model.joints[jid]
            if axis is not None:
                idx.append(self.chart.translation_index(jid, axis)[1])
            else:
                idx.extend(range(j.idx_v, j.idx_v + j.nv))
        return idx

    def coordinate(self, name: str) -> int:
        """The ``q`` index of a one-coordinate joint, or of a free-flyer's ``"joint:x|y|z"``.

        Raises:
            UnknownName: No such joint.
            InvalidInput: A joint with several coordinates named without an axis.
        """
        jid, axis = self._joint(name)
        if axis is not None:
            return self.chart.translation_index(jid, axis)[0]
        j = self.mech.model.joints[jid]
        if j.nq != 1:
            raise InvalidInput(
                "coordinate", f"joint {name!r} has {j.nq} coordinates; name one as 'joint:x'"
            )
        return int(j.idx_q)

    def on_chart(self, fn, at: Sequence[int] = (0,)):
        """``fn`` with its configuration arguments ``at`` normalized and their Jacobians raw.

        ``fn(*blocks) -> (value, jacobians)`` is written in the tangent space (Pinocchio's
        derivatives); for a flat model it is returned unchanged.
        """
        if self.chart.flat:
            return fn
        chart = self.chart

        def wrapped(*blocks):
            args = list(blocks)
            raw = {i: args[i] for i in at}
            for i in at:
                args[i] = chart.normalize(args[i])
            val, jacs = fn(*args)
            jacs = list(jacs)
            for i in at:
                jacs[i] = chart.chain(raw[i], jacs[i])
            return val, jacs

        return wrapped

    # -- constraint sets ------------------------------------------------------------------
    def points(
        self, feet: Sequence[str]
    ) -> tuple[Points, dict[str, tuple[np.ndarray, np.ndarray]]]:
        """The loop closures and ``feet`` as point pairs, and each foot's kept rows.

        Feet are held against a world point at the origin; redundant rows are dropped at the
        reference posture. For each foot: its kept rows' positions and axes.
        """
        for f in feet:
            if f not in self.mech.feet:
                raise UnknownName("foot", f, self.mech.feet, self.mech.name)
        pairs = self._loops + [self._foot_pair(f) for f in feet]
        full = Points(self.mech, pairs)
        rows = _independent(full.jacobian(self.mech.q0))
        pts = Points(self.mech, pairs, rows)
        first = 3 * len(self._loops)
        out: dict[str, tuple[np.ndarray, np.ndarray]] = {}
        for i, f in enumerate(feet):
            axes = np.arange(first + 3 * i, first + 3 * i + 3)
            keep = np.flatnonzero(np.isin(rows, axes))
            out[f] = (keep, rows[keep] - first - 3 * i)
        return pts, out

    def _foot_pair(self, foot: str) -> tuple[Point, Point]:
        """A held foot against the ground: its frame, or a rolling foot's centre ``r`` up."""
        point = foot_point(self.mech, foot)
        radius = self.rolling.get(foot, 0.0)
        if not radius:
            return point, Point(0, pin.SE3.Identity())
        return (
            Point(point.joint, point.placement, radius),
            Point(0, pin.SE3(np.eye(3), np.array([0.0, 0.0, radius]))),
        )

    def _add_phase(self, ph: Phase, entry: ImpactJoin | str | None, prev: Phase | None) -> None:
        prob, mech, nv = self.problem, self.mech, self.nv
        pv, pts, n_loop_rows, kept = self._begin_phase(ph, entry, prev)
        n_c = pts.size
        q_lo, q_hi = mech.model.lowerPositionLimit, mech.model.upperPositionLimit
        v_max = mech.model.velocityLimit
        effort = mech.actuator_effort_limits
        q0 = mech.q0
        pv.fractions, pv.weights = _samples(self.method, ph.nodes)
        skip = self._skipped_rows(pts, pv.foot_rows, n_loop_rows, entry, kept)
        for k in range(len(pv.fractions)):
            tag = pv.label(k)
            pv.q.append(prob.variable(f"{tag}.q", self.nq, q_lo, q_hi, q0))
            self._q_names.add(pv.q[-1].name)
            if self.chart.units:
                self._unit(f"{tag}.unit", pv.q[-1])
            pv.v.append(prob.variable(f"{tag}.v", nv, -v_max, v_max))
            pv.a.append(prob.variable(f"{tag}.a", nv))
            pv.tau.append(prob.variable(f"{tag}.tau", self.n_act, -effort, effort))
            pv.forces.append(prob.variable(f"{tag}.mu", n_c))
            self._node(tag, pv, k, pts, n_loop_rows, skip if k == 0 else None)
        self._phase_points[ph.name] = pts
        for k in range(ph.nodes):
            self._interval(f"{ph.name}[{k}:{k + 1}]", pv, k, pts)
        self.vars[ph.name] = pv

    def _unit(self, name: str, q: Var) -> None:
        """The unit-norm rows of a sample's quaternions and circles (exact Hessian: 2λ I)."""
        chart = self.chart

        def hessian(lam, x):
            h = np.zeros((self.nq, self.nq))
            for k, (start, n) in enumerate(chart.units):
                h[range(start, start + n), range(start, start + n)] = 2.0 * lam[k]
            return h

        def unit(x):
            val, jac = chart.unit(x)
            return val, [jac]

        self.problem.constrain(name, [q], len(chart.units), unit, hessian=hessian)

    def _begin_phase(
        self, ph: Phase, entry: ImpactJoin | str | None, prev: Phase | None
    ) -> tuple[PhaseVars, Points, int, set[str]]:
        """A phase's duration, held points and anchors: ``(vars, points, loop rows, kept feet)``."""
        prob = self.problem
        lo, hi = ph.bounds
        dur = prob.variable(f"{ph.name}.T", 1, lo, hi, ph.guess or 0.5 * (lo + hi))
        pv = PhaseVars(ph, dur)
        pts, foot_rows = self.points(ph.contacts)
        pv.foot_rows = foot_rows
        n_loop_rows = int(np.sum(pts.rows < 3 * len(self._loops)))
        # Anchors: one per held foot and phase, at ground height. A foot held across a
        # continuous join keeps the previous phase's anchor (the same contact). The gait's
        # first phase holding feet fixes its horizontal position: its first foot's anchor at
        # x = y = 0 (the other feet's horizontal anchors are free: a double support).
        kept = set(prev.contacts) if (entry == "continuous" and prev is not None) else set()
        if ph.contacts:
            first = not any(p.anchors is not None for p in self.vars.values())
            axes = np.concatenate([foot_rows[f][1] for f in ph.contacts])
            lead = np.arange(len(axes)) < len(foot_rows[ph.contacts[0]][1])
            fixed = (axes == 2) | (first & lead)
            pv.anchors = prob.variable(
                f"{ph.name}.anchor",
                len(axes),
                np.where(fixed, 0.0, -np.inf),
                np.where(fixed, 0.0, np.inf),
            )
            if kept and prev is not None and prev.name in self.vars:
                self._share_anchors(pv, self.vars[prev.name], kept)
        return pv, pts, n_loop_rows, kept

    def _defect(
        self,
        name: str,
        terms: Sequence[tuple[Var, float, float]],
        at: Var,
        gamma: Var,
        dur: Var,
        n: int,
        pts: Points,
    ) -> None:
        """Add ``Σ (c + d h) x − J_c(at)ᵀ γ = 0`` over ``terms = [(x, c, d), ...]``, ``h = T/n``.

        One form for every interpolation and update rule; ``at`` may be one of the ``x``. On
        a model with quaternion or circle coordinates the configurations' ``Σ c x`` (its
        ``c`` sum to zero) is ``Σ c (x_ref ⊖ x)`` from the first with a negative ``c``.
        """
        nv, n_c = self.nv, pts.size
        blocks: list[Var] = []
        for x in [*(x for x, _, _ in terms), at]:
            if all(b.name != x.name for b in blocks):
                blocks.append(x)
        names = [b.name for b in blocks]
        i_at = names.index(at.name)
        blocks += [gamma, dur]
        pos = [names.index(x.name) for x, _, _ in terms]
        eye = np.eye(nv)
        chart = self.chart
        on_group, i_ref = self._on_group(name, terms, pos)

        def fn(*args):
            h = args[-1][0] / n
            val = np.zeros(nv)
            jacs = [np.zeros((nv, b.size)) for b in blocks]
            d_t = np.zeros(nv)
            for p, (_, c, d), g in zip(pos, terms, on_group, strict=True):
                if g:  # c (x_ref ⊖ x), exact on the group
                    diff, d_ref, d_x = chart.difference(args[i_ref], args[p])
                    val += c * diff
                    jacs[p] = jacs[p] + c * d_x
                    jacs[i_ref] = jacs[i_ref] + c * d_ref
                    continue
                val += (c + d * h) * args[p]
                jacs[p] = jacs[p] + (c + d * h) * eye
                d_t += d * args[p] / n
            if n_c:
                q_raw, g = args[i_at], args[-2]
                q_at = chart.normalize(q_raw)
                jac = pts.jacobian(q_at)
                val -= jac.T @ g
                jacs[i_at] = jacs[i_at] - chart.chain(q_raw, pts.d_jac_transpose_times(q_at, g))
                jacs[-2] = -jac.T
            jacs[-1] = d_t[:, None]
            return val, jacs

        starts = np.concatenate([[0], np.cumsum([b.size for b in blocks])])
        at_, g_ = slice(starts[i_at], starts[i_at + 1]), slice(starts[-3], starts[-2])

        def hessian(lam, *args):
            """Exact but for ``γᵀ J(q) λ``'s curvature in ``q``: differences of its gradient."""
            h = np.zeros((starts[-1], starts[-1]))
            for p, (_, _, d) in zip(pos, terms, strict=True):  # the step h = T/n times x
                h[starts[p] : starts[p + 1], -1] += d / n * lam
            h[-1, :] = h[:, -1]
            if n_c:
                q_at, g = args[i_at], args[-2]
                cross = -pts.d_jac_times(q_at, lam)  # ∂²/∂γ∂q of −λᵀ J(q)ᵀ γ
                h[g_, at_] = cross
                h[at_, g_] = cross.T
                base = pts.d_jac_times(q_at, lam).T @ g
                for j in range(nv):
                    step = 1e-7 * max(1.0, abs(q_at[j]))
                    z = q_at.copy()
                    z[j] += step
                    h[at_, starts[i_at] + j] = -(pts.d_jac_times(z, lam).T @ g - base) / step
                h[at_, at_] = 0.5 * (h[at_, at_] + h[at_, at_].T)
            return h

        nonlinear = {i_at, len(blocks) - 1}
        if any(on_group):
            nonlinear |= {p for p, g in zip(pos, on_group, strict=True) if g}
        linear = tuple(i for i in range(len(blocks)) if i not in nonlinear)
        exact = (
            (hessian if self.hessian == "exact" else None)
            if chart.flat
            else self._group_defect_hessian(terms, pos, on_group, i_ref, blocks, i_at, n, pts)
        )
        self.problem.constrain(name, blocks, nv, fn, linear=linear, hessian=exact)

    def _group_defect_hessian(self, terms, pos, on_group, i_ref, blocks, i_at, n, pts):
        """A rule's Hessian on the group (:data:`~pinleg.optimize.nlp.HessFn`).

        The difference part and the ``γ`` part differenced apart, each cheap on its own; the
        step's ``T`` column and the ``γ``-``q`` cross term exact.
        """
        chart, n_c = self.chart, pts.size
        starts = np.concatenate([[0], np.cumsum([b.size for b in blocks])])
        at_ = slice(starts[i_at], starts[i_at + 1])
        g_ = slice(starts[-3], starts[-2])

        group_blocks = (
            sorted({i_ref} | {p for p, g in zip(pos, on_group, strict=True) if g})
            if any(on_group)
            else []
        )

        def diff_gradient(lam, args) -> list[np.ndarray]:
            """``∂/∂x`` of ``λᵀ Σ c (x_ref ⊖ x)`` for each group block (raw coordinates)."""
            out = {b: np.zeros(blocks[b].size) for b in group_blocks}
            for p, (_, c, _), g in zip(pos, terms, on_group, strict=True):
                if g:
                    _, d_ref, d_x = chart.difference(args[i_ref], args[p])
                    out[p] += c * (lam @ d_x)
                    out[i_ref] += c * (lam @ d_ref)
            return [out[b] for b in group_blocks]

        def contact_gradient(lam, q_raw, g):
            return -g @ chart.chain(q_raw, pts.d_jac_times(chart.normalize(q_raw), lam))

        def hessian_on_group(lam, *args):
            h = np.zeros((starts[-1], starts[-1]))
            for p, (_, _, d) in zip(pos, terms, strict=True):  # the step h = T/n times y
                if d:
                    h[starts[p] : starts[p + 1], -1] += d / n * lam
            h[-1, :] = h[:, -1]
            if group_blocks:
                base = diff_gradient(lam, args)
                for b in group_blocks:
                    for j in range(blocks[b].size):
                        moved = list(args)
                        z = args[b].copy()
                        step = 1e-7 * max(1.0, abs(z[j]))
                        z[j] += step
                        moved[b] = z
                        for bb, g1, g0 in zip(
                            group_blocks, diff_gradient(lam, moved), base, strict=True
                        ):
                            h[starts[bb] : starts[bb + 1], starts[b] + j] += (g1 - g0) / step
            if n_c:
                q_at, g = args[i_at], args[-2]
                cross = -chart.chain(q_at, pts.d_jac_times(chart.normalize(q_at), lam))
                h[g_, at_] = cross
                h[at_, g_] = cross.T
                base_c = contact_gradient(lam, q_at, g)
                for j in range(q_at.size):
                    z = q_at.copy()
                    step = 1e-7 * max(1.0, abs(z[j]))
                    z[j] += step
                    h[at_, starts[i_at] + j] += (contact_gradient(lam, z, g) - base_c) / step
            cfg = np.concatenate(  # symmetric in the configurations
                [np.arange(starts[b], starts[b + 1]) for b in sorted({*group_blocks, i_at})]
            )
            block = h[np.ix_(cfg, cfg)]
            h[np.ix_(cfg, cfg)] = 0.5 * (block + block.T)
            return h

        return hessian_on_group

    def _on_group(
        self, name: str, terms: Sequence[tuple[Var, float, float]], pos: list[int]
    ) -> tuple[list[bool], int]:
        """Which terms of a rule are configurations on the group, and the reference block.

        The configurations' weights sum to zero (a difference); the reference is the first
        with a negative weight (the interval's start).
        """
        on_group = [
            not self.chart.flat and x.name in self._q_names and c != 0.0 for x, c, _ in terms
        ]
        if not any(on_group):
            return on_group, -1
        coeffs = [c for (_, c, _), g in zip(terms, on_group, strict=True) if g]
        if abs(sum(coeffs)) > 1e-12:
            raise AssertionError(f"{name}: configuration weights {coeffs} do not sum to 0")
        ref = next(p for p, (_, c, _), g in zip(pos, terms, on_group, strict=True) if g and c < 0)
        return on_group, ref

    @staticmethod
    def _skipped_rows(pts, foot_rows, n_loop, entry, kept) -> tuple[np.ndarray, np.ndarray] | None:
        """Rows of a phase's first node that its entry already imposes.

        Returned as ``(position rows, velocity rows)``: they would make the constraint
        Jacobian rank-deficient.

        Entered through a join, the loops close at the first node because they closed at the
        previous phase's last node (a reset maps closed states to closed states); feet held
        across a continuous join are where and as fast as before; after an impact the held
        feet's velocities are the impact's (``J v⁺ = 0``). Their positions after an impact
        stay: they carry the touchdown condition through the relabelling.
        """
        if entry is None:
            return None
        loops = np.arange(n_loop)
        feet_kept = [foot_rows[f][0] for f in kept if f in foot_rows]
        kept_rows = np.concatenate(feet_kept) if feet_kept else np.zeros(0, int)
        pos = np.union1d(loops, kept_rows)
        if entry == "continuous":
            vel = pos
        else:
            vel = np.arange(pts.size)
        return pos.astype(int), vel.astype(int)

    def _share_anchors(self, pv: PhaseVars, prev: PhaseVars, kept: set[str]) -> None:
        """Tie the anchors of feet held across a continuous join to the previous phase's."""

        def offsets(p: PhaseVars) -> dict[str, np.ndarray]:
            out, pos = {}, 0
            for f in p.phase.contacts:
                n = len(p.foot_rows[f][1])
                out[f] = np.arange(pos, pos + n)
                pos += n
            return out

        assert pv.anchors is not None and prev.anchors is not None
        mine, theirs = offsets(pv), offsets(prev)
        here, there = pv.anchors, prev.anchors
        for f in sorted(kept & set(pv.phase.contacts)):
            a = np.eye(here.size)[mine[f]]
            b = np.eye(there.size)[theirs[f]]
            self.problem.constrain(
                f"{pv.phase.name}.anchor[{f}]",
                [here, there],
                len(mine[f]),
                lambda x, y, a=a, b=b: (a @ x - b @ y, [a, -b]),
                linear=(0, 1),
            )

    def _node(
        self,
        tag: str,
        pv: PhaseVars,
        k: int,
        pts: Points,
        n_loop: int,
        skip: tuple[np.ndarray, np.ndarray] | None = None,
        kinematic_only: bool = False,
    ) -> None:
        """Node ``k``'s equations of motion and constraint levels.

        ``kinematic_only``: the position and velocity levels alone (a shooting node, whose
        dynamics are integrated).
        """
        prob, sel, nv = self.problem, self.selection, self.nv
        rnea = self.dynamics
        n_c = pts.size

        def dynamics(q, v, a, tau, mu):
            t, dq, dv, da = rnea(q, v, a)
            if n_c:
                jac = pts.jacobian(q)
                return t - sel @ tau - jac.T @ mu, [
                    dq - pts.d_jac_transpose_times(q, mu),
                    dv,
                    da,
                    -sel,
                    -jac.T,
                ]
            return t - sel @ tau, [dq, dv, da, -sel, np.zeros((nv, 0))]

        q, v = pv.q[k], pv.v[k]
        if not kinematic_only:
            a = pv.a[k]
            prob.constrain(
                f"{tag}.dynamics",
                [q, v, a, pv.tau[k], pv.forces[k]],
                nv,
                self.on_chart(dynamics),
                linear=(2, 3, 4),
                hessian=None if self.chart.flat else self._dynamics_hessian(pts),
            )
        if not n_c:
            return
        anchor_map = np.zeros((n_c, n_c - n_loop))
        anchor_map[n_loop:, :] = np.eye(n_c - n_loop)

        def position(q, *anchor):
            val = pts.position(q)
            jac = pts.jacobian(q)
            if anchor:
                return val - anchor_map @ anchor[0], [jac, -anchor_map]
            return val, [jac]

        pos_rows = np.arange(n_c) if skip is None else np.setdiff1d(np.arange(n_c), skip[0])
        vel_rows = np.arange(n_c) if skip is None else np.setdiff1d(np.arange(n_c), skip[1])

        def rows_of(fn, rows):
            fn = self.on_chart(fn)

            def sub(*args):
                val, jacs = fn(*args)
                return val[rows], [j[rows] for j in jacs]

            return sub

        blocks = [q] + ([pv.anchors] if pv.anchors is not None else [])
        if len(pos_rows):
            prob.constrain(
                f"{tag}.position", blocks, len(pos_rows), rows_of(position, pos_rows), linear=(1,)
            )

        def velocity(q, v):
            jac = pts.jacobian(q)
            return jac @ v, [pts.d_jac_times(q, v), jac]

        group = not self.chart.flat
        if len(vel_rows):
            prob.constrain(
                f"{tag}.velocity",
                [q, v],
                len(vel_rows),
                rows_of(velocity, vel_rows),
                linear=(1,),
                hessian=self._velocity_hessian(pts, vel_rows) if group else None,
            )

        def acceleration(q, v, a):
            val, dq, dv, da = pts.acceleration(q, v, a)
            return val, [dq, dv, da]

        if not kinematic_only:
            prob.constrain(
                f"{tag}.acceleration",
                [q, v, a],
                n_c,
                self.on_chart(acceleration),
                linear=(2,),
                hessian=self._acceleration_hessian(pts) if group else None,
            )

    def _q_differences(self, h: np.ndarray, gradient, q: np.ndarray) -> None:
        """Add forward differences of ``gradient`` over raw ``q`` to columns ``0..nq`` of ``h``.

        The rows are the first ``len(gradient(q))``.
        """
        base = gradient(q)
        rows = slice(0, len(base))
        for j in range(self.nq):
            z = q.copy()
            step = 1e-7 * max(1.0, abs(q[j]))
            z[j] += step
            h[rows, j] += (gradient(z) - base) / step

    def _acceleration_hessian(self, pts: Points):
        """The acceleration rows' Hessian on the group (:data:`HessFn`).

        ``λᵀ φ̈ = λᵀ (J a + J̇ v)`` with ``J̇ v = ∂(J v)/∂q · v`` (the derivative along
        ``q ⊕ v t``), so ``λᵀ J̇ v = vᵀ K v`` with ``K = (∂(Jᵀλ)/∂q)ᵀ``: the ``v-v`` block
        is ``K + Kᵀ`` and the ``a-q`` block ``∂(Jᵀλ)/∂q``, both exact from one
        :meth:`~pinleg.optimize.derivatives.Points.d_jac_transpose_times` (two RNEA
        derivative passes); only the ``q`` columns are differences of the exact gradient.
        Differencing the ``v`` columns too cost one acceleration-derivative pass each (on
        the quadruped, a third of an exact Hessian's time).
        """
        chart, nq, nv = self.chart, self.nq, self.nv
        iq, iv, ia = slice(0, nq), slice(nq, nq + nv), slice(nq + nv, nq + 2 * nv)

        def gradient(lam, q_raw, v, a):
            _, dq, dv, _ = pts.acceleration(chart.normalize(q_raw), v, a)
            return np.concatenate([lam @ chart.chain(q_raw, dq), lam @ dv])

        def hessian(lam, q, v, a):
            h = np.zeros((nq + 2 * nv, nq + 2 * nv))
            self._q_differences(h, lambda z: gradient(lam, z, v, a), q)
            dt = pts.d_jac_transpose_times(chart.normalize(q), lam)  # [j, i] = ∂ᵢ(Jᵀλ)ⱼ
            h[iv, iv] = dt + dt.T
            h[ia, iq] = chart.chain(q, dt)
            h[iq, ia] = h[ia, iq].T
            h[iq, iv] = h[iv, iq].T
            h[iq, iq] = 0.5 * (h[iq, iq] + h[iq, iq].T)
            return h

        return hessian

    def _velocity_hessian(self, pts: Points, rows: np.ndarray):
        """The velocity rows' Hessian on the group (:data:`HessFn`), rows ``rows`` kept.

        ``λᵀ J v`` is linear in ``v``: the ``v-q`` block ``∂(Jᵀλ)/∂q`` is exact, ``v-v`` is
        zero, and only the ``q`` columns are differences.
        """
        chart, nq, nv = self.chart, self.nq, self.nv
        iq, iv = slice(0, nq), slice(nq, nq + nv)

        def hessian(lam, q, v):
            full = np.zeros(pts.size)
            full[rows] = lam
            h = np.zeros((nq + nv, nq + nv))
            self._q_differences(
                h,
                lambda z: full @ chart.chain(z, pts.d_jac_times(chart.normalize(z), v)),
                q,
            )
            h[iv, iq] = chart.chain(q, pts.d_jac_transpose_times(chart.normalize(q), full))
            h[iq, iv] = h[iv, iq].T
            h[iq, iq] = 0.5 * (h[iq, iq] + h[iq, iq].T)
            return h

        return hessian

    def _dynamics_hessian(self, pts: Points):
        """The dynamics rows' Hessian on the group, term by term (:data:`HessFn`).

        ``λᵀ(rnea(q, v, a) − Sᵀτ − J(q)ᵀμ)``: differences of the RNEA part's exact gradient
        over ``q`` and ``v`` (each an RNEA derivative pass), of the contact part's
        ``−μᵀ ∂(J λ)/∂q`` over ``q`` (a kinematics pass each), and the cross term
        ``−∂(J λ)/∂q`` exact; differencing the whole row's gradient would redo the contact
        part for every velocity column (on a 3-D robot with many loops, most of the cost).
        """
        chart, rnea, nq, nv, n_act, n_c = (
            self.chart,
            self.dynamics,
            self.nq,
            self.nv,
            self.n_act,
            pts.size,
        )
        iq, iv, ia = slice(0, nq), slice(nq, nq + nv), slice(nq + nv, nq + 2 * nv)
        im = slice(nq + 2 * nv + n_act, nq + 2 * nv + n_act + n_c)
        size = nq + 2 * nv + n_act + n_c

        def rnea_gradient(lam, q_raw, v, a):
            _, dq, dv, da = rnea(chart.normalize(q_raw), v, a)
            return np.concatenate([lam @ chart.chain(q_raw, dq), lam @ dv, lam @ da])

        def contact_gradient(lam, mu, q_raw):
            if not n_c:
                return np.zeros(nq)
            return -mu @ chart.chain(q_raw, pts.d_jac_times(chart.normalize(q_raw), lam))

        def hessian(lam, q, v, a, tau, mu):
            h = np.zeros((size, size))
            base = rnea_gradient(lam, q, v, a)
            rows = slice(0, nq + 2 * nv)
            for j in range(nq + nv):
                z_q, z_v = q.copy(), v.copy()
                step = 1e-7 * max(1.0, abs(q[j] if j < nq else v[j - nq]))
                if j < nq:
                    z_q[j] += step
                else:
                    z_v[j - nq] += step
                h[rows, j] = (rnea_gradient(lam, z_q, z_v, a) - base) / step
            if n_c:
                self._q_differences(h, lambda z: contact_gradient(lam, mu, z), q)
                cross = -chart.chain(q, pts.d_jac_times(chart.normalize(q), lam))  # (n_c, nq)
                h[im, iq] = cross
                h[iq, im] = cross.T
            # the a-rows of the q and v columns are the exact ∂²/∂a∂(q, v); mirror them
            h[iq, ia] = h[ia, iq].T
            h[iv, ia] = h[ia, iv].T
            qv = slice(0, nq + nv)
            h[qv, qv] = 0.5 * (h[qv, qv] + h[qv, qv].T)
            return h

        return hessian

    def _interval(self, tag: str, pv: PhaseVars, k: int, pts: Points) -> None:
        """Interval ``k``'s integration rule (trapezoidal, or Hermite–Simpson via its midpoint)."""
        prob, n, n_c = self.problem, pv.phase.nodes, pts.size
        T = pv.duration
        if self.method == "trapezoidal":
            i, j = k, k + 1
        else:
            i, c, j = 2 * k, 2 * k + 1, 2 * k + 2
        q0, q1, v0, v1, a0, a1 = pv.q[i], pv.q[j], pv.v[i], pv.v[j], pv.a[i], pv.a[j]
        gq = prob.variable(f"{tag}.gamma_q", n_c)
        gv = prob.variable(f"{tag}.gamma_v", n_c)
        if self.method == "trapezoidal":
            rule_q, rule_v = _trapezoidal(q0, q1, v0, v1), _trapezoidal(v0, v1, a0, a1)
        else:
            qc, vc, ac = pv.q[c], pv.v[c], pv.a[c]
            gqc = prob.variable(f"{tag}.gamma_qc", n_c)
            gvc = prob.variable(f"{tag}.gamma_vc", n_c)
            self._defect(f"{tag}.q_mid", _hermite(qc, q0, q1, v0, v1), qc, gqc, T, n, pts)
            self._defect(f"{tag}.v_mid", _hermite(vc, v0, v1, a0, a1), qc, gvc, T, n, pts)
            rule_q, rule_v = _simpson(q0, q1, v0, vc, v1), _simpson(v0, v1, a0, ac, a1)
        self._defect(f"{tag}.q", rule_q, q1, gq, T, n, pts)
        self._defect(f"{tag}.v", rule_v, q1, gv, T, n, pts)

    # -- joins ----------------------------------------------------------------------------
    def _relabel(self, relabel) -> tuple[np.ndarray, np.ndarray]:
        """``(R_q, R_v)`` of an impact's relabelling.

        One ``(nv, nv)`` matrix (flat models) or a pair ``((nq, nq), (nv, nv))``
        (:func:`pinleg.dynamics.mirror_relabel`).
        """
        nq, nv = self.nq, self.nv
        if relabel is None:
            return np.eye(nq), np.eye(nv)
        if isinstance(relabel, tuple | list) and len(relabel) == 2:
            r_q, r_v = (np.asarray(x, dtype=float) for x in relabel)
        else:
            r_q = r_v = np.asarray(relabel, dtype=float)
            if nq != nv:
                raise InvalidInput(
                    "relabel",
                    f"{self.mech.name} has nq = {nq} ≠ nv = {nv}: give the pair (R_q, R_v) "
                    "(pinleg.dynamics.mirror_relabel)",
                )
        if r_q.shape != (nq, nq) or r_v.shape != (nv, nv):
            raise InvalidInput(
                "relabel",
                f"shapes {r_q.shape} and {r_v.shape}, expected ({nq}, {nq}) and ({nv}, {nv})",
            )
        return r_q, r_v

    def _join_q(self, name: str, before: Var, after: Var, keep: np.ndarray, r=None) -> None:
        """``after = R before`` on the rows ``keep`` (on the group: their world difference).

        ``R`` acts on the raw coordinates (``(nq, nq)``; a mirror maps unit quaternions to
        unit quaternions).
        """
        if not self.chart.flat:
            chart = self.chart
            r_q = np.eye(self.nq) if r is None else r

            def on_group(e, s):
                d, de, ds = chart.world_difference(r_q @ e, s)
                return d[keep], [de[keep] @ r_q, ds[keep]]

            self.problem.constrain(name, [before, after], len(keep), on_group)
            return
        r = np.eye(self.nv) if r is None else r
        rk, sel = r[keep], np.eye(self.nv)[keep]
        self.problem.constrain(
            name,
            [before, after],
            len(keep),
            lambda e, s: (sel @ s - rk @ e, [-rk, sel]),
            linear=(0, 1),
        )

    def _continuity(self, tag: str, a: PhaseVars, b: PhaseVars, free: Sequence[int]) -> None:
        keep = np.setdiff1d(np.arange(self.nv), np.asarray(free, dtype=int))
        self._join_q(f"{tag}.q", a.q[-1], b.q[0], keep)
        eye = np.eye(self.nv)
        self.problem.constrain(
            f"{tag}.v", [a.v[-1], b.v[0]], self.nv, lambda e, s: (s - e, [-eye, eye]), linear=(0, 1)
        )

    def _impact(
        self, tag: str, a: PhaseVars, b: PhaseVars, imp: ImpactJoin, free: Sequence[int]
    ) -> None:
        """The impact and relabelling between two phases.

        ``M(q⁻)(v⁺ − v⁻) = J_iᵀ Λ``, ``J_i v⁺ = 0`` (the feet ``imp.feet`` and the loops),
        ``q_next = R q⁻`` (but ``free``), ``v_next = R v⁺``. The touchdown itself (striking
        feet at ground height) is the next phase's first-node position constraint.
        """
        prob, nv, rnea = self.problem, self.nv, self.dynamics
        r_q, r = self._relabel(imp.relabel)
        pts, foot_rows = self.points(imp.feet)
        vp = prob.variable(f"{tag}.v_plus", nv)
        impulse = prob.variable(f"{tag}.impulse", pts.size)
        q_m, v_m = a.q[-1], a.v[-1]

        def momentum(q, vm, vplus, lam):
            mx, dmx = rnea.mass_times(q, vplus - vm)
            jac = pts.jacobian(q)
            m = rnea.mass(q)
            return mx - jac.T @ lam, [dmx - pts.d_jac_transpose_times(q, lam), -m, m, -jac.T]

        prob.constrain(
            f"{tag}.momentum",
            [q_m, v_m, vp, impulse],
            nv,
            self.on_chart(momentum),
            linear=(1, 2, 3),
        )

        def stopped(q, vplus):
            jac = pts.jacobian(q)
            return jac @ vplus, [pts.d_jac_times(q, vplus), jac]

        prob.constrain(f"{tag}.stopped", [q_m, vp], pts.size, self.on_chart(stopped), linear=(1,))
        keep = np.setdiff1d(np.arange(nv), np.asarray(free, dtype=int))
        self._join_q(f"{tag}.q", q_m, b.q[0], keep, r_q)
        prob.constrain(
            f"{tag}.v",
            [vp, b.v[0]],
            nv,
            lambda vpl, vs: (vs - r @ vpl, [-r, np.eye(nv)]),
            linear=(0, 1),
        )
        self.impacts[tag] = (vp, impulse, foot_rows)
        self._impact_points[tag] = pts
        self._before_impact[tag] = a.phase.name

    def guess_impacts(self, phase: str | None = None) -> None:
        """Guess the impacts (``v⁺``, impulses) from the guessed pre-impact states.

        pinleg's impact map at the guessed last node of the phase each impact ends (only
        those that end ``phase``, if given): its ``v⁺``, and the feet's impulses. With loops
        (whose kept rows are the transcription's, not the map's) every impulse row, the
        feet's too, is the least-squares solution of the momentum rows ``M Δv = J_iᵀ Λ``.
        An impact whose guessed state opens the loops keeps its guess.
        """
        p = self.problem
        for tag, (vp, impulse, rows) in self.impacts.items():
            before = self.vars[self._before_impact[tag]]
            if phase is not None and before.phase.name != phase:
                continue
            q = p.value(p.guess, before.q[-1])
            v = p.value(p.guess, before.v[-1])
            try:
                feet = [
                    RollingContact(f, self.rolling[f]) if f in self.rolling else f for f in rows
                ]
                res = impact(self.mech, q, v, contacts=feet, actuators="free")
            except LoopNotClosed:  # a guess that opens the loops: keep the zero guess
                continue
            p.set_guess(vp, res.v_plus)
            pts = self._impact_points[tag]
            if np.any(pts.rows < 3 * len(self._loops)):  # loops: every row on the kept rows
                qn = self.chart.normalize(q)
                momentum = self.dynamics.mass(qn) @ (res.v_plus - v)
                p.set_guess(impulse, np.linalg.lstsq(pts.jacobian(qn).T, momentum, rcond=None)[0])
                continue
            lam = np.asarray(res.contact_impulses).reshape(-1, 3)
            p.set_guess(
                impulse, np.concatenate([lam[i][axes] for i, (_, axes) in enumerate(rows.values())])
            )

    def guess_inputs(self, phase: str | None = None) -> None:
        """Guess accelerations, efforts, constraint forces and anchors from the guessed motion.

        For each phase (only ``phase``, if given), from its guessed ``q``, ``v`` and duration:
        ``a`` by differences of the sampled velocities (second order inside, first at the
        ends); at every sample ``(τ, μ)`` the least-squares, least-norm solution of the
        equations of motion ``rnea(q, v, a) = Sᵀ τ + J_cᵀ μ`` (clipped to the effort bounds);
        the held feet's free anchor axes at the feet's positions at the first sample. Call
        after guessing the motion (:meth:`set_guess` or the problem's ``set_guess``), before
        :meth:`guess_impacts` and :func:`~pinleg.optimize.terms.guess_slacks`.

        Raises:
            UnknownName: A phase the gait does not have.
        """
        if phase is not None and phase not in self.vars:
            raise UnknownName("phase", phase, list(self.vars), self.mech.name)
        p = self.problem
        for name, pv in self.vars.items():
            if phase is not None and name != phase:
                continue
            pts = self._phase_points[name]
            qs = [self.chart.normalize(p.value(p.guess, x)) for x in pv.q]
            vs = np.array([p.value(p.guess, x) for x in pv.v])
            times = pv.fractions * float(p.value(p.guess, pv.duration)[0])
            acc = np.gradient(vs, times, axis=0) if len(times) > 1 else np.zeros_like(vs)
            for k, q in enumerate(qs):
                tau = self.dynamics(q, vs[k], acc[k])[0]
                jac = pts.jacobian(q) if pts.size else np.zeros((0, self.nv))
                x = np.linalg.lstsq(np.hstack([self.selection, jac.T]), tau, rcond=None)[0]
                p.set_guess(pv.a[k], acc[k])
                p.set_guess(pv.tau[k], x[: self.n_act])
                p.set_guess(pv.forces[k], x[self.n_act :])
            if pv.anchors is not None:
                lo, hi = p.bounds
                free = lo[pv.anchors.index] < hi[pv.anchors.index]
                at = pts.position(qs[0])[pts.size - pv.anchors.size :]  # the feet's rows
                p.set_guess(pv.anchors, np.where(free, at, p.value(p.guess, pv.anchors)))

    # -- reading a solution ---------------------------------------------------------------
    def trajectory(self, values: dict[str, np.ndarray], phase: str) -> dict[str, np.ndarray]:
        """A phase's samples from a solution: ``t, q, v, a, tau, forces`` (stacked per sample).

        Samples are the nodes, and under Hermite–Simpson the midpoints between them.
        """
        pv = self.vars[phase]
        dur = float(values[pv.duration.name][0])
        out = {"t": pv.fractions * dur}
        for key in ("q", "v", "a", "tau", "forces"):
            out[key] = np.array([values[x.name] for x in getattr(pv, key)])
        return out

    def set_guess(
        self, phase: str, t: np.ndarray, q: np.ndarray, v: np.ndarray, duration: float | None = None
    ) -> None:
        """Initial guess of a phase's samples from a sampled motion (linear interpolation)."""
        pv = self.vars[phase]
        dur = float(t[-1] - t[0]) if duration is None else duration
        self.problem.set_guess(pv.duration, dur)
        tn = t[0] + pv.fractions * dur
        for k, tk in enumerate(tn):
            self.problem.set_guess(
                pv.q[k],
                self.chart.normalize(np.array([np.interp(tk, t, q[:, i]) for i in range(self.nq)])),
            )
            self.problem.set_guess(
                pv.v[k], np.array([np.interp(tk, t, v[:, i]) for i in range(self.nv)])
            )
