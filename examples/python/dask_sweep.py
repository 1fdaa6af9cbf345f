"""The seed-000 speed sweep as sharded Dask tasks, merged into the single-machine result.

    pip install "dask[distributed]"
    python examples/python/dask_sweep.py [SCHEDULER_ADDRESS] [--shards N] [--out DIR]

Without a scheduler address a LocalCluster (2 worker processes, 1 thread each) is started
here; with one (for example tcp://head-node:8786, a dask-scheduler started on a cluster,
workers started with `dask-worker tcp://head-node:8786`) the shards run there. Each task
computes shard K of N of examples/quick-speed-sweep.toml (121 speed ratios, 200 + 50
revolutions) and returns its shard file; the client merges them into DIR (default
gearwhirl-out/python-dask-sweep): the bifurcation figure, CSV and NPY are byte for byte what
`gearwhirl run examples/quick-speed-sweep.toml` writes on one machine.
GEARWHIRL_EXAMPLE_QUICK=1 shrinks the sweep to 13 points of 20 + 8 revolutions.
"""

import argparse
import os
import time

from dask.distributed import Client, LocalCluster

import gearwhirl.dask as gwd

HERE = os.path.dirname(os.path.abspath(__file__))
STUDY = os.path.join(HERE, "..", "quick-speed-sweep.toml")
QUICK = os.environ.get("GEARWHIRL_EXAMPLE_QUICK") == "1"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scheduler", nargs="?", help="address of a running dask scheduler")
    ap.add_argument("--shards", type=int, default=6, help="number of shards (tasks), default 6")
    ap.add_argument("--out", default=os.path.join("gearwhirl-out", "python-dask-sweep"))
    args = ap.parse_args()

    with open(STUDY, encoding="utf-8") as f:
        text = f.read()
    sets = {}
    if QUICK:
        text = text.replace("steps = 121", "steps = 13")
        sets = {"integration.transient_revolutions": 20, "integration.recorded_revolutions": 8}

    if args.scheduler:
        client, cluster = Client(args.scheduler), None
    else:
        cluster = LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None)
        client = Client(cluster)
    try:
        start = time.perf_counter()
        r = gwd.run_sharded(
            client, text, shards=args.shards, out=args.out, set=sets, threads=1,
            progress=lambda done, total: print(f"shard {done}/{total} finished", flush=True),
        )
        took = time.perf_counter() - start
        print(f"merged {args.shards} shards into {args.out} in {took:.1f} s")
        for a in r.get("analyses", []):
            print(f"  {a.get('kind')} {a.get('name', '')}: {len(a.get('points', []))} points, "
                  f"{a.get('failures', 0)} not ok")
        print("  files:", ", ".join(sorted(os.listdir(args.out))))
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


# The guard matters: LocalCluster starts its workers by re-importing this file.
if __name__ == "__main__":
    main()
