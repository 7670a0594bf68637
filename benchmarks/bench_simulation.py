"""Simulation cost and loop drift: pinleg's simulate beside MuJoCo on the exported model.

For each looped leg, 10 s of passive motion from the reference posture at rest (gravity only,
pinleg with its joints' hard stops, MuJoCo with the exported joint ranges):

* pinleg's ``simulate`` (DOP853 with error control, projection onto the loops at each
  sample): wall time per simulated second, right-hand-side evaluations, the time per
  evaluation against a bare ``pin.constraintDynamics`` call (its floor), the largest loop
  residual a projection removed, and the residual at 10 s;
* MuJoCo on the same robot exported by :func:`pinleg.model.formats.mjcf_writer.to_mjcf`
  (light rods as tendons): ``mj_step`` with the Euler and the RK4 integrator at the file's
  0.5 ms, time per step and per simulated second, and its loop residual at 10 s (MuJoCo's
  loops are soft: the residual is what its equality constraints leave).

The two do not integrate the same dynamics to the same accuracy: pinleg holds the loops to
its assembly tolerance and the integration to its tolerances; MuJoCo steps at a fixed step
with soft loops. Run ``python benchmarks/bench_simulation.py`` (needs mujoco). Figures, not
tests.
"""

from __future__ import annotations

import sys
import time

import mujoco
import numpy as np
import pinocchio as pin
from bench_kinematics import per_call

import pinleg
from pinleg import dynamics as dyn
from pinleg import kinematics as kin
from pinleg.model.formats.mjcf_writer import to_mjcf

DURATION = 10.0


def bench(name: str) -> None:
    m = pinleg.load(name)
    v0 = np.zeros(m.nv)
    t0 = time.perf_counter()
    # the joints' hard stops on (the default): with them ignored the passive
    # hybrid_quadruped_leg collapses past its limits into a singular pose at 0.64 s
    sim = dyn.simulate(m, m.q0, v0, DURATION, 0.01)
    wall = time.perf_counter() - t0
    c = dyn.forward_solver(m)
    tau = np.zeros(m.nv)
    t_cd = per_call(lambda: pin.constraintDynamics(m.model, c.data, m.q0, v0, tau, c.models,
                                                   c.datas, c.prox))
    print(f"\n{name} (nv = {m.nv}, {len(m.closures)} loops), {DURATION:g} s passive, "
          f"{len(sim.stops)} hard-stop events")
    print(f"  pinleg simulate: {wall / DURATION * 1e3:8.1f} ms per simulated s, "
          f"{sim.evaluations} evaluations, {wall / sim.evaluations * 1e6:.1f} µs each = "
          f"{wall / sim.evaluations / t_cd:.1f} x pin.constraintDynamics "
          f"({t_cd * 1e6:.1f} µs); largest residual a projection removed "
          f"{sim.position_drift.max():.1e} m, at {DURATION:g} s "
          f"{np.abs(kin.loop_residual(m, sim.q[-1])).max():.1e} m")
    exported = to_mjcf(m, rods="tendons")
    for integrator in ("EULER", "RK4"):
        model = mujoco.MjModel.from_xml_string(exported.xml)
        model.opt.integrator = getattr(mujoco.mjtIntegrator, f"mjINT_{integrator}")
        data = mujoco.MjData(model)
        data.qpos[:] = exported.qpos(m.q0)
        n = int(round(DURATION / model.opt.timestep))
        t0 = time.perf_counter()
        for _ in range(n):
            mujoco.mj_step(model, data)
        wall = time.perf_counter() - t0
        mujoco.mj_forward(model, data)
        loops = data.efc_type == mujoco.mjtConstraint.mjCNSTR_EQUALITY
        print(f"  MuJoCo mj_step {integrator:<5} (dt {model.opt.timestep * 1e3:g} ms): "
              f"{wall / DURATION * 1e3:8.1f} ms per simulated s, {wall / n * 1e6:.1f} µs per "
              f"step; loop residual at {DURATION:g} s "
              f"{np.abs(data.efc_pos[loops]).max(initial=0.0):.1e}")


if __name__ == "__main__":
    for robot in sys.argv[1:] or ["ostrich_leg", "hybrid_quadruped_leg", "parallel_ankle"]:
        bench(robot)
