#!/usr/bin/env python3
"""Your own simulator flies hexmpc's controller: a plain numpy model of the hexacopter (Eq. 8 of
Aoki et al., 2021: Table 4's airframe, the rotor layout of Eq. 3), integrated by classical RK4,
closes the loop with hexmpc.Controller, the same C/GMRES solver `hexmpc run` flies. The same
flight by `hexmpc run` (CVODE) is the yardstick.

    PYTHONPATH=build/python python3 examples/python/numpy_rk4_loop.py --out out/rk4_loop
"""
import argparse
import time
from pathlib import Path

import numpy as np

import hexmpc

ROOT = Path(__file__).resolve().parents[2]


class NumpyHexacopter:
    """x = [position, velocity, body rates, quaternion q0..q3] (Eq. 1) under six rotor thrusts."""

    AZIMUTH_DEG = np.array([-30.0, -90.0, -150.0, 150.0, 90.0, 30.0])  # rotors 1..6, from Eq. (3)
    SPIN = np.array([1.0, -1.0, 1.0, -1.0, 1.0, -1.0])

    def __init__(self, airframe, stopped_rotors):
        self.m, self.g = airframe["mass"], airframe["gravity"]
        self.I = np.array(airframe["inertia"], dtype=float)
        self.I_inv = np.linalg.inv(self.I)
        self.gamma = airframe["drag_coefficient"]
        a = np.radians(self.AZIMUTH_DEG)
        l, k = airframe["arm_length"], airframe["rotor_coefficient"]
        self.T = np.vstack([l * np.sin(a), -l * np.cos(a), k * self.SPIN])  # torque per thrust, Eq. (3)
        self.u_min, self.u_max = airframe["u_min"], airframe["u_max"]
        self.working = np.ones(6, dtype=bool)
        self.working[[r - 1 for r in stopped_rotors]] = False

    def actuators(self, command):
        """Working rotors clipped to [u_min, u_max]; stopped rotors give no thrust (Sec. 2.2)."""
        return np.where(self.working, np.clip(command, self.u_min, self.u_max), 0.0)

    def f(self, x, u):
        v, w, q = x[3:6], x[6:9], x[9:13]
        q0, q1, q2, q3 = q
        a = u.sum() / self.m
        acc = a * np.array([2 * (q0 * q2 + q1 * q3), 2 * (q2 * q3 - q0 * q1), q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3])
        acc[2] -= self.g
        drag = np.array([0.0, 0.0, self.gamma * w[2]])
        w_dot = self.I_inv @ (self.T @ u - np.cross(w, self.I @ w) - drag)  # Euler's equation (6)
        q_dot = 0.5 * np.array([-q1 * w[0] - q2 * w[1] - q3 * w[2],
                                q0 * w[0] + q2 * w[2] - q3 * w[1],
                                q0 * w[1] - q1 * w[2] + q3 * w[0],
                                q0 * w[2] + q1 * w[1] - q2 * w[0]])  # Eq. (7)
        return np.concatenate([v, acc, w_dot, q_dot])

    def rk4(self, x, u, dt, substeps):
        h = dt / substeps
        for _ in range(substeps):
            k1 = self.f(x, u)
            k2 = self.f(x + 0.5 * h * k1, u)
            k3 = self.f(x + 0.5 * h * k2, u)
            k4 = self.f(x + h * k3, u)
            x = x + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        return x


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenario", default=str(ROOT / "configs" / "recommended" / "case1.json"))
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--substeps", type=int, default=2, help="RK4 steps per control sample")
    ap.add_argument("--out", default="out/rk4_loop", help="directory for trajectory.csv")
    args = ap.parse_args()

    sets = {"/simulation/duration": args.duration}
    controller = hexmpc.Controller(args.scenario, set=sets)
    s = controller.scenario  # the resolved scenario: the airframe, the failure, the initial state
    plant = NumpyHexacopter(s["airframe"], s["failure"]["stopped_rotors"])
    init = s["initial_state"]
    x = np.array(init["position"] + init["velocity"] + init["angular_velocity"] + init["quaternion"], dtype=float)

    dt = controller.dt
    samples = round(args.duration / dt)
    xs = np.empty((samples + 1, 13))
    start = time.perf_counter()
    u = controller.reset(0.0, x)
    for k in range(samples + 1):
        xs[k] = x
        if k == samples:
            break
        x = plant.rk4(x, plant.actuators(u), dt, args.substeps)
        u = controller.update((k + 1) * dt, x)
    wall = time.perf_counter() - start

    reference = hexmpc.run(args.scenario, set=sets)  # the same flight, CVODE plant
    ref = reference.trace_array[:, 1:14]
    diff = np.abs(xs - ref).max()
    target = np.array(s["cost"]["state_reference"][:3])
    final_error = np.linalg.norm(xs[-1, :3] - target)
    print(f"numpy RK4 plant ({args.substeps} steps per {dt * 1e3:g} ms sample) + hexmpc.Controller: "
          f"{samples} samples in {wall:.2f} s; final position error {final_error:.4f} m")
    print(f"largest state difference from `hexmpc run` (CVODE) over {args.duration:g} s: {diff:.3e}")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    header = "t,x,y,z,vx,vy,vz,wx,wy,wz,q0,q1,q2,q3"
    np.savetxt(out / "trajectory.csv", np.column_stack([np.arange(samples + 1) * dt, xs]), delimiter=",",
               header=header, comments="")
    print(f"wrote {out / 'trajectory.csv'}")
    if not np.isfinite(xs).all() or final_error > 0.3:
        raise SystemExit("the RK4 loop did not recover")


if __name__ == "__main__":
    main()
