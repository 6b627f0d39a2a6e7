#!/usr/bin/env python3
"""The Python module's speed on the paper scene, in one run: steps per second
of Simulation.step(1) called in a Python loop, of step(n), of formsim.run and
of the CLI; and two scenes run in two threads against one after the other.
Medians of --repetitions; prints a markdown table.

    PYTHONPATH=build/python python3 bench/python_bench.py [--cli build/ui/formsim]
"""

import argparse
import os
import statistics
import subprocess
import threading
import time

import formsim

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def timed(f):
    t0 = time.perf_counter()
    f()
    return time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cli", default=os.path.join(ROOT, "build", "ui", "formsim"))
    ap.add_argument("--repetitions", type=int, default=5)
    args = ap.parse_args()
    steps = formsim.run("paper")["steps"]

    def loop_of_one():
        sim = formsim.Simulation("paper")
        while not sim.done:
            sim.step(1)

    def one_call():
        formsim.Simulation("paper").step(steps)

    def two_threads():
        ts = [threading.Thread(target=formsim.run, args=("paper",)) for _ in range(2)]
        for t in ts:
            t.start()
        for t in ts:
            t.join()

    figures = {
        "Simulation.step(1) in a Python loop": loop_of_one,
        "Simulation.step(n), one call": one_call,
        "formsim.run": lambda: formsim.run("paper"),
        "formsim run (CLI process)": lambda: subprocess.run([args.cli, "run", "paper", "-q"],
                                                            check=False, capture_output=True),
        "two runs one after the other": lambda: (formsim.run("paper"), formsim.run("paper")),
        "two runs in two threads": two_threads,
    }
    med = {name: statistics.median(timed(f) for _ in range(args.repetitions))
           for name, f in figures.items()}
    print(f"paper scene, {steps} steps; medians of {args.repetitions} in one run\n")
    print("| | median s | steps/s |\n|---|---|---|")
    for name, s in med.items():
        n = 2 * steps if name.startswith("two") else steps
        print(f"| {name} | {s:.4f} | {n / s:,.0f} |")
    print(f"\nstep(n) / step(1)-loop speed: {med['Simulation.step(1) in a Python loop'] / med['Simulation.step(n), one call']:.1f}x")
    print(f"two threads / one after the other, time: "
          f"{med['two runs in two threads'] / med['two runs one after the other']:.2f}")


if __name__ == "__main__":
    main()
