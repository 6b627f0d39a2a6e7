"""formsim from Python: run scenes, step simulations, read their state as numpy.

    import formsim
    m = formsim.run("paper")                  # the metrics of `formsim run --metrics`
    sim = formsim.Simulation("paper")
    sim.step(100); sim.poses()                # (N, 3) array of x, y, theta

See docs/python.md.
"""

from ._formsim import (Scene, SceneError, Simulation, SweepError, load, loads, planners, run,
                       sweep_header, sweep_row, sweep_size)

__all__ = ["Scene", "SceneError", "Simulation", "SweepError", "load", "loads", "planners", "run",
           "sweep_header", "sweep_row", "sweep_size"]
