"""Sharded gearwhirl sweeps on a Dask cluster (``dask.distributed``).

The same sharding as ``gearwhirl run --shard K/N`` and ``gearwhirl merge``, driven by Dask::

    from dask.distributed import Client, LocalCluster
    import gearwhirl.dask as gwd

    with LocalCluster(n_workers=2, threads_per_worker=1) as cluster, Client(cluster) as client:
        r = gwd.run_sharded(client, "examples/quick-speed-sweep.toml", shards=8,
                            out="gearwhirl-out/quick-dask")

Each of the N tasks computes shard K of N (the sweep points with index i mod N = K - 1) in a
temporary folder on its worker and returns the bytes of its shard file
(``shard-K-of-N.json``), so the workers need no shared file system: the client writes the
shard files to ``shards_dir`` (default: a temporary folder, removed afterwards) and merges
them into ``out``. The merged folder equals a single-machine run of the study byte for byte
(data and figures), as the command line's ``merge`` guarantees; the fingerprint check of the
merge refuses shards of another study or program version.

The study travels to the workers as TOML text (a study-file path is read on the client), so a
study that names other files by relative path needs them on every worker. Dask itself is not
a dependency of gearwhirl: ``pip install "dask[distributed]"``.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from typing import Any, Callable, Dict, Mapping, Optional

from . import _Source, merge as _merge

COMMANDS = ("run", "map", "bifurcation")


def _study_text(study, preset: Optional[str]):
    """(TOML text or None, preset) for a study argument, readable by any worker."""
    src = _Source(study, preset)
    try:
        if src.path is None:
            return None, src.preset
        with open(src.path, encoding="utf-8") as f:
            return f.read(), src.preset
    finally:
        src.close()


def shard_task(
    command: str,
    study_text: Optional[str],
    preset: Optional[str],
    set: Optional[Mapping[str, Any]],
    k: int,
    n: int,
    threads: Optional[int],
    kwargs: Mapping[str, Any],
):
    """One Dask task: shard ``k`` of ``n`` of ``command`` computed in a temporary folder;
    returns ``(file name, bytes)`` of its shard file. Runs on a worker."""
    import gearwhirl as gw

    fn = {"run": gw.run, "map": gw.map, "bifurcation": gw.bifurcation}[command]
    tmp = tempfile.mkdtemp(prefix=f"gearwhirl-shard-{k}-of-{n}-")
    try:
        out = os.path.join(tmp, "out")
        fn(study_text, preset=preset, set=set, out=out, threads=threads, shard=(k, n), **kwargs)
        name = f"shard-{k}-of-{n}.json"
        with open(os.path.join(out, name), "rb") as f:
            return name, f.read()
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def run_sharded(
    client,
    study=None,
    *,
    shards: int,
    out,
    command: str = "run",
    preset: Optional[str] = None,
    set: Optional[Mapping[str, Any]] = None,
    threads: Optional[int] = None,
    shards_dir=None,
    progress: Optional[Callable[[int, int], Any]] = None,
    **kwargs: Any,
) -> Dict[str, Any]:
    """Runs ``command`` (``run``, ``map`` or ``bifurcation``; for ``bifurcation`` pass
    ``param``, ``from_``, ``to``, ``steps`` and its other options as keywords) as ``shards``
    Dask tasks on ``client`` and merges the shard files into ``out``; returns the merge's
    summary. ``threads`` is the worker threads of each task (default: all of the worker's
    cores). ``shards_dir`` keeps the shard files (default: a temporary folder).
    ``progress(done, total)`` is called as shards finish. A failed shard raises its error
    (``ValueError`` for bad input, ``RuntimeError`` for a failed computation) and nothing is
    merged."""
    from dask.distributed import as_completed

    if command not in COMMANDS:
        raise ValueError(f"command = `{command}`: allowed {', '.join(COMMANDS)}")
    if isinstance(shards, bool) or not isinstance(shards, int) or shards < 1:
        raise ValueError(f"shards = {shards!r}: allowed a whole number >= 1")
    text, preset = _study_text(study, preset)
    futures = [
        client.submit(
            shard_task, command, text, preset, dict(set or {}), k, shards, threads,
            dict(kwargs), pure=False,
        )
        for k in range(1, shards + 1)
    ]
    keep = shards_dir is not None
    folder = os.fspath(shards_dir) if keep else tempfile.mkdtemp(prefix="gearwhirl-shards-")
    try:
        os.makedirs(folder, exist_ok=True)
        files = []
        done = 0
        for fut in as_completed(futures):
            name, data = fut.result()
            path = os.path.join(folder, name)
            with open(path, "wb") as f:
                f.write(data)
            files.append(path)
            done += 1
            if progress is not None:
                progress(done, shards)
        files.sort()
        return _merge(files, out)
    finally:
        for fut in futures:
            fut.cancel()
        if not keep:
            shutil.rmtree(folder, ignore_errors=True)
