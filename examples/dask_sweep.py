#!/usr/bin/env python3
"""`formsim sweep` on a Dask cluster: the same Cartesian product of --set
values and seeds, run through the Python module, and DIR/results.csv with
the same rows in the same order (wall_time_s aside).

    PYTHONPATH=build/python python3 examples/dask_sweep.py paper \\
        --set formation.epsilon=2:5:1 --seeds 1..2 --workers 2 --out out/dask

A LocalCluster of --workers processes by default; --scheduler ADDRESS uses a
running cluster instead (its workers must import formsim too).
"""

import argparse
import os
import sys
import tempfile

import formsim


def run_row(scene, sets, seeds, index):
    # Imported on the worker: each worker process loads the module once.
    import formsim as worker_formsim
    return worker_formsim.sweep_row(scene, sets, seeds, index)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scene", metavar="SCENE", help="scene file, or a shipped scene's name")
    ap.add_argument("--set", dest="sets", action="append", default=[], metavar="KEY=VALUES",
                    help="swept key and its values, as formsim sweep takes them (repeatable)")
    ap.add_argument("--seeds", metavar="A..B", help="seeds to run each combination with")
    ap.add_argument("--workers", type=int, default=2, metavar="N",
                    help="LocalCluster worker processes (default 2)")
    ap.add_argument("--scheduler", metavar="ADDRESS", help="a running Dask scheduler instead")
    ap.add_argument("--out", required=True, metavar="DIR", help="output folder for results.csv")
    args = ap.parse_args()
    if args.workers < 1:
        ap.error("--workers must be at least 1")

    try:
        total = formsim.sweep_size(args.scene, args.sets, args.seeds)
        header = formsim.sweep_header(args.scene, args.sets, args.seeds)
    except (formsim.SweepError, formsim.SceneError) as e:
        print(f"dask_sweep: {e}", file=sys.stderr)
        return 2

    from dask.distributed import Client, LocalCluster, as_completed
    if args.scheduler:
        client = Client(args.scheduler)
    else:
        client = Client(LocalCluster(n_workers=args.workers, threads_per_worker=1,
                                     processes=True, dashboard_address=None))
    with client:
        futures = client.map(run_row, [args.scene] * total, [args.sets] * total,
                             [args.seeds] * total, list(range(total)), pure=False)
        rows = {}
        for done, future in enumerate(as_completed(futures), 1):
            rows[futures.index(future)] = future.result()
            print(f"\rdask_sweep: {done}/{total} runs", end="", file=sys.stderr, flush=True)
        print(file=sys.stderr)

    os.makedirs(args.out, exist_ok=True)
    target = os.path.join(args.out, "results.csv")
    fd, tmp = tempfile.mkstemp(dir=args.out, prefix=".results.", suffix=".csv")
    with os.fdopen(fd, "w") as f:
        f.write(header + "".join(rows[i] for i in range(total)))
    os.replace(tmp, target)  # never a truncated file at the target
    print(f"dask_sweep: wrote {target} ({total} runs)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
