#!/usr/bin/env python3
"""A leader planner written in Python: a potential field on what the leader's
rays have returned, driving the paper's scene through formsim's external
planner; its metrics are printed beside the free-region planner's.

    PYTHONPATH=build/python python3 examples/python_planner.py [SCENE]

The followers still run SBC/SSC (eqs. 2-3); only the leader's commands come
from here, once per sensor scan, as a robot's would.
"""

import math
import sys

import numpy as np

import formsim


def potential_field(pose, goal, points, speed, reach=30.0, gain=400.0):
    """Heading and speed: pulled to the goal, pushed off every sensed point
    nearer than `reach` (the formation's width and a margin)."""
    x, y, theta = pose
    to_goal = np.array(goal) - np.array([x, y])
    force = to_goal / max(np.linalg.norm(to_goal), 1e-9)
    slow = 1.0
    if len(points):
        d = points - np.array([x, y])
        r = np.linalg.norm(d, axis=1)
        near = (r < reach) & (r > 1e-6)
        if near.any():
            push = -(d[near] / r[near, None] ** 3).sum(axis=0) * gain / len(r[near])
            force = force + push
            slow = max(0.3, min(1.0, (r[near].min() - 5.0) / reach))
    heading = math.atan2(force[1], force[0])
    error = math.atan2(math.sin(heading - theta), math.cos(heading - theta))
    return speed * slow * max(0.0, math.cos(error)), 2.0 * error


def run_potential_field(scene_name):
    sim = formsim.Simulation(scene_name, planner="external")
    (formation,) = sim.scene.formations
    leader, goal, speed = formation["leader"], formation["goal"], formation["speed"]
    steps_per_scan = 10  # the sensor's 10 Hz at dt = 0.01
    while not sim.done:
        frame = sim.frame()
        v, omega = potential_field(sim.poses()[0], goal, frame["sensed_points"], speed)
        sim.command(leader, v, omega)
        sim.step(steps_per_scan)
    return sim.metrics()


def main():
    scene = sys.argv[1] if len(sys.argv) > 1 else "paper"
    rows = {"potential field (Python)": run_potential_field(scene),
            "free region (formsim)": formsim.run(scene)}
    keys = ["planner", "contacts", "reached_goal", "time_to_goal", "path_length",
            "min_clearance", "formation_error_rms"]
    print(f"{'':26}" + "".join(f"{k:>20}" for k in keys))
    for name, m in rows.items():
        cells = []
        for k in keys:
            v = m[k]
            cells.append(f"{v:>20.3f}" if isinstance(v, float) else f"{str(v):>20}")
        print(f"{name:26}" + "".join(cells))


if __name__ == "__main__":
    main()
