"""gearwhirl from Python: geared rotor-journal-bearing dynamics.

Every command of the ``gearwhirl`` program is a function with the same name and defaults::

    import gearwhirl as gw
    r = gw.simulate("water-gear-rotor", set={"model.speed_ratio": 0.33})
    r["poincare"]["x_b"]          # numpy float64 array, one value per revolution

A study is a preset name (``gw.presets()``), a study-file path, TOML text or a dict with the
study file's tables; ``set={"key": value}`` overrides keys (the keys of ``gearwhirl keys``,
as with ``--set``).

Results are dicts: the command's ``--json`` summary, equal bit for bit to the command line's,
with every list of numbers as a numpy array (float64, or int64 when every item is an integer;
NaN where the JSON has ``null``) and every list of equal-length number lists as a 2-D float64
array. Helpers add arrays that the summary does not carry (``simulate(...)["series"]``, the
long-format ``bifurcation(...)["diagram"]``).

Errors: bad input raises ``ValueError`` with the command line's message (naming the field); a
failed computation raises ``RuntimeError`` with its status (and, when the command printed a
summary first, that summary as the exception's ``result`` attribute).

Long work releases the GIL. ``progress=callable(done, total)`` is called from the calling
thread as work advances (``progress=True`` shows a tqdm bar when tqdm is installed). Ctrl-C
stops a seed-000 sweep or map before its next point: the finished points stay saved in the
output folder and ``resume=True`` computes only the rest; other commands finish first, then
``KeyboardInterrupt`` is raised.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from typing import Any, Callable, Dict, List, Mapping, Optional, Union

import numpy as np

from . import _gearwhirl

__version__ = _gearwhirl.__version__

__all__ = [
    "simulate",
    "bifurcation",
    "run",
    "map",
    "merge",
    "lyapunov",
    "dimension",
    "embed",
    "equilibrium",
    "stability",
    "response",
    "bearing",
    "keys",
    "spectrum",
    "keys_text",
    "presets",
    "load_npy_series",
    "load_csv",
]

Study = Union[str, "os.PathLike[str]", Mapping[str, Any], None]
Progress = Union[bool, Callable[[int, int], Any], None]


def presets() -> List[str]:
    """The preset names of the registry (``water-gear-rotor``, ``backlash-gear-pair``, ...)."""
    return list(_gearwhirl.presets())


def _set_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float, np.integer, np.floating)):
        return repr(float(v)) if isinstance(v, (float, np.floating)) else str(int(v))
    if isinstance(v, str):
        return v
    return json.dumps(v)


def _sets(set: Optional[Mapping[str, Any]]) -> List[str]:
    if not set:
        return []
    return [f"{k}={_set_value(v)}" for k, v in set.items()]


class _Source:
    """A study argument resolved to (study file path, preset), with a temporary file for
    TOML text or a dict (removed by ``close``)."""

    def __init__(self, study: Study, preset: Optional[str]):
        self.path: Optional[str] = None
        self.preset = preset
        self._tmp: Optional[str] = None
        if study is None:
            return
        if isinstance(study, Mapping):
            text = _gearwhirl.json_to_toml(json.dumps(study))
            self._write(text)
        elif isinstance(study, os.PathLike):
            self.path = os.fspath(study)
        elif isinstance(study, str):
            if study in _gearwhirl.presets() and preset is None:
                self.preset = study
            elif "\n" in study or "=" in study:
                self._write(study)
            else:
                self.path = study
        else:
            raise TypeError(
                "study: expected a preset name, a path, TOML text or a dict, "
                f"got {type(study).__name__}"
            )

    def _write(self, text: str) -> None:
        self._tmp = tempfile.mkdtemp(prefix="gearwhirl-study-")
        self.path = os.path.join(self._tmp, "study.toml")
        with open(self.path, "w", encoding="utf-8") as f:
            f.write(text)

    def close(self) -> None:
        if self._tmp is not None:
            shutil.rmtree(self._tmp, ignore_errors=True)


class _Tqdm:
    """A progress callback drawing a tqdm bar (one bar per loop)."""

    def __init__(self) -> None:
        from tqdm.auto import tqdm  # noqa: F401 (checked by the caller)

        self._tqdm = tqdm
        self._bar = None
        self._total = None

    def __call__(self, done: int, total: int) -> None:
        if self._bar is None or total != self._total or done < self._bar.n:
            self.close()
            self._bar = self._tqdm(total=total)
            self._total = total
        self._bar.update(done - self._bar.n)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()
            self._bar = None


def _progress(progress: Progress):
    if progress is True:
        try:
            return _Tqdm()
        except ImportError:
            return None
    if progress is False or progress is None:
        return None
    if not callable(progress):
        raise TypeError("progress: expected a callable(done, total), True or None")
    return progress


Shard = Union[str, "tuple[int, int]", None]


def _shard(shard: Shard) -> Optional[str]:
    """``"K/N"`` or ``(K, N)`` as the ``--shard`` text (checked by the native module)."""
    if shard is None:
        return None
    if isinstance(shard, str):
        return shard
    if isinstance(shard, (tuple, list)) and len(shard) == 2:
        k, n = shard
        return f"{int(k)}/{int(n)}"
    raise TypeError(f"shard: expected \"K/N\" or (K, N), got {shard!r}")


def _call(fn, study: Study, preset, set, out, threads, progress, **kw):
    src = _Source(study, preset)
    cb = _progress(progress)
    try:
        return fn(
            study=src.path,
            preset=src.preset,
            sets=_sets(set),
            out=None if out is None else os.fspath(out),
            threads=threads,
            progress=cb,
            **kw,
        )
    finally:
        if isinstance(cb, _Tqdm):
            cb.close()
        src.close()


def load_npy_series(folder: Union[str, "os.PathLike[str]"], stem: str) -> Dict[str, np.ndarray]:
    """The time series ``<stem>-series.npy`` of an output folder as ``{column: array}``, with
    the column names of ``<stem>-series.columns.txt`` (one per line)."""
    folder = os.fspath(folder)
    data = np.load(os.path.join(folder, f"{stem}-series.npy"))
    names_file = os.path.join(folder, f"{stem}-series.columns.txt")
    with open(names_file, encoding="utf-8") as f:
        names = [n.strip() for n in f.read().replace(",", "\n").split("\n") if n.strip()]
    if len(names) != data.shape[1]:
        names = [f"c{k}" for k in range(data.shape[1])]
    return {n: np.ascontiguousarray(data[:, k]) for k, n in enumerate(names)}


def simulate(
    study: Study = None,
    *,
    preset: Optional[str] = None,
    set: Optional[Mapping[str, Any]] = None,
    out=None,
    threads: Optional[int] = None,
    progress: Progress = None,
    series: bool = True,
) -> Dict[str, Any]:
    """``gearwhirl simulate``: integrate one operating point."""
    tmp = None
    if series and out is None:
        tmp = tempfile.mkdtemp(prefix="gearwhirl-simulate-")
        where = tmp
    else:
        where = out
    try:
        r = _call(_gearwhirl.simulate, study, preset, set, where, threads, progress)
        if series and where is not None and r.get("status") == "ok":
            try:
                r["series"] = load_npy_series(where, "simulate")
            except FileNotFoundError:
                pass
        if tmp is not None:
            r.pop("files", None)
        return r
    finally:
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)


def _diagram(r: Dict[str, Any]) -> Dict[str, np.ndarray]:
    points = r.get("points") or []
    comps: List[str] = []
    for p in points:
        sec = p.get("poincare") or {}
        comps = [k for k in sec.keys()]
        if comps:
            break
    cols: Dict[str, List[np.ndarray]] = {"value": []}
    for c in comps:
        cols[c] = []
    for p in points:
        sec = p.get("poincare") or {}
        n = len(sec[comps[0]]) if comps and comps[0] in sec else 0
        cols["value"].append(np.full(n, p["value"], dtype=np.float64))
        for c in comps:
            cols[c].append(np.asarray(sec.get(c, np.zeros(0)), dtype=np.float64)[:n])
    return {
        k: (np.concatenate(v) if v else np.zeros(0, dtype=np.float64)) for k, v in cols.items()
    }


def bifurcation(
    study: Study = None,
    *,
    param: str,
    from_: float,
    to: float,
    steps: int,
    continuation: str = "none",
    resume: bool = False,
    mle: bool = False,
    waterfall: Optional[str] = None,
    shard: Shard = None,
    preset: Optional[str] = None,
    set: Optional[Mapping[str, Any]] = None,
    out=None,
    threads: Optional[int] = None,
    progress: Progress = None,
) -> Dict[str, Any]:
    """``gearwhirl bifurcation``: a one-parameter sweep sampled on the section."""
    r = _call(
        _gearwhirl.bifurcation, study, preset, set, out, threads, progress,
        param=param, from_=float(from_), to=float(to), steps=int(steps),
        continuation=continuation, resume=resume, mle=mle, waterfall=waterfall,
        shard=_shard(shard),
    )
    if isinstance(r.get("points"), list):  # not for a shard (its summary counts points)
        r["values"] = np.array([p["value"] for p in r["points"]], dtype=np.float64)
        r["diagram"] = _diagram(r)
    return r


def run(
    study: Study,
    *,
    out=None,
    resume: bool = False,
    shard: Shard = None,
    preset: Optional[str] = None,
    set: Optional[Mapping[str, Any]] = None,
    threads: Optional[int] = None,
    progress: Progress = None,
) -> Dict[str, Any]:
    """``gearwhirl run STUDY``: every ``[[analysis]]`` of a study, written to ``out``."""
    return _call(
        _gearwhirl.run, study, preset, set, out, threads, progress,
        resume=resume, shard=_shard(shard),
    )


def map(
    study: Study,
    *,
    out=None,
    resume: bool = False,
    shard: Shard = None,
    preset: Optional[str] = None,
    set: Optional[Mapping[str, Any]] = None,
    threads: Optional[int] = None,
    progress: Progress = None,
) -> Dict[str, Any]:
    """``gearwhirl map STUDY``: the study's two-parameter maps."""
    return _call(
        _gearwhirl.map, study, preset, set, out, threads, progress,
        resume=resume, shard=_shard(shard),
    )


def merge(
    files, out, *, progress: Progress = None
) -> Dict[str, Any]:
    """``gearwhirl merge FILES... --out OUT``: the shard files of one study joined into exactly
    the single-machine result (data and figures), computing no sweep point."""
    cb = _progress(progress)
    try:
        return _gearwhirl.merge(
            files=[os.fspath(f) for f in files], out=os.fspath(out), progress=cb
        )
    finally:
        if isinstance(cb, _Tqdm):
            cb.close()


def lyapunov(
    study: Study = None,
    *,
    spectrum: bool = False,
    separation: float = 1e-8,
    data=None,
    column: Optional[str] = None,
    embedding: Optional[int] = None,
    delay: Optional[int] = None,
    sample_interval: Optional[float] = None,
    method: str = "rosenstein",
    preset: Optional[str] = None,
    set: Optional[Mapping[str, Any]] = None,
    out=None,
    threads: Optional[int] = None,
    progress: Progress = None,
) -> Dict[str, Any]:
    """``gearwhirl lyapunov``: largest exponent (and with ``spectrum=True`` the spectrum)."""
    return _call(
        _gearwhirl.lyapunov, study, preset, set, out, threads, progress,
        spectrum=spectrum, separation=float(separation),
        data=None if data is None else os.fspath(data), column=column,
        embedding=embedding, delay=delay, sample_interval=sample_interval, method=method,
    )


def spectrum(study: Study = None, **kw) -> Dict[str, Any]:
    """``gearwhirl lyapunov --spectrum``: the full Lyapunov spectrum (QR method)."""
    return lyapunov(study, spectrum=True, **kw)


def dimension(
    study: Study = None,
    *,
    data=None,
    column: Optional[str] = None,
    embedding: Optional[int] = None,
    delay: Optional[int] = None,
    theiler: Optional[int] = None,
    radii: Optional[str] = None,
    preset: Optional[str] = None,
    set: Optional[Mapping[str, Any]] = None,
    out=None,
    threads: Optional[int] = None,
    progress: Progress = None,
) -> Dict[str, Any]:
    """``gearwhirl dimension``: correlation dimension D2 (Grassberger-Procaccia)."""
    return _call(
        _gearwhirl.dimension, study, preset, set, out, threads, progress,
        data=None if data is None else os.fspath(data), column=column,
        embedding=embedding, delay=delay, theiler=theiler, radii=radii,
    )


def embed(
    study: Study = None,
    *,
    data=None,
    column: Optional[str] = None,
    embedding: Optional[int] = None,
    delay: Optional[int] = None,
    max_dimension: int = 10,
    preset: Optional[str] = None,
    set: Optional[Mapping[str, Any]] = None,
    out=None,
    threads: Optional[int] = None,
    progress: Progress = None,
) -> Dict[str, Any]:
    """``gearwhirl embed``: delay and embedding-dimension suggestions."""
    return _call(
        _gearwhirl.embed, study, preset, set, out, threads, progress,
        data=None if data is None else os.fspath(data), column=column,
        embedding=embedding, delay=delay, max_dimension=max_dimension,
    )


def equilibrium(study: Study = None, *, preset=None, set=None, out=None, threads=None,
                progress: Progress = None) -> Dict[str, Any]:
    """``gearwhirl equilibrium``: the gear pair's quasistatic journal equilibrium."""
    return _call(_gearwhirl.equilibrium, study, preset, set, out, threads, progress)


def stability(study: Study = None, *, preset=None, set=None, out=None, threads=None,
              progress: Progress = None) -> Dict[str, Any]:
    """``gearwhirl stability``: the gear pair's linear stability and oil-whirl onset."""
    return _call(_gearwhirl.stability, study, preset, set, out, threads, progress)


def load_csv(path: Union[str, "os.PathLike[str]"]) -> Dict[str, np.ndarray]:
    """A CSV table written by gearwhirl (one header row) as ``{column: float64 array}``."""
    with open(os.fspath(path), encoding="utf-8") as f:
        names = f.readline().strip().split(",")
    data = np.loadtxt(os.fspath(path), delimiter=",", skiprows=1, dtype=np.float64, ndmin=2)
    return {n: np.ascontiguousarray(data[:, k]) for k, n in enumerate(names)}


def _pressure_field(table: Dict[str, np.ndarray]) -> Dict[str, np.ndarray]:
    theta = table["theta_deg"]
    z = table["z_m"]
    n_axial = int(np.argmax(theta != theta[0])) if np.any(theta != theta[0]) else len(theta)
    n_theta = len(theta) // n_axial
    field: Dict[str, np.ndarray] = {
        "theta_deg": np.ascontiguousarray(theta[::n_axial]),
        "z_m": np.ascontiguousarray(z[:n_axial]),
    }
    for k, v in table.items():
        if k not in ("theta_deg", "z_m"):
            field[k] = v.reshape(n_theta, n_axial)
    return field


def bearing(study: Study = None, *, preset=None, set=None, out=None, threads=None,
            progress: Progress = None, fields: bool = True) -> Dict[str, Any]:
    """``gearwhirl bearing``: a static finite journal-bearing study.

    With ``fields=True`` (the default) the result also holds the pressure field of the
    operating point, ``r["pressure"]`` (``theta_deg`` (n_theta,), ``z_m`` (n_axial,) and
    ``pressure_pa``, ``contact_pressure_pa`` (n_theta, n_axial) arrays), and the mid-plane
    profile ``r["midplane"]`` (1-D arrays), read from the output folder (a temporary one when
    ``out`` is None)."""
    tmp = None
    if fields and out is None:
        tmp = tempfile.mkdtemp(prefix="gearwhirl-bearing-")
    where = tmp if tmp is not None else out
    try:
        r = _call(_gearwhirl.bearing, study, preset, set, where, threads, progress)
        if fields and where is not None:
            p = os.path.join(os.fspath(where), "bearing-pressure.csv")
            if os.path.exists(p):
                r["pressure"] = _pressure_field(load_csv(p))
            m = os.path.join(os.fspath(where), "bearing-midplane.csv")
            if os.path.exists(m):
                r["midplane"] = load_csv(m)
        return r
    finally:
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)


def response(
    study: Study = None,
    *,
    param: str,
    from_: float,
    to: float,
    steps: int,
    one_way: bool = False,
    preset: Optional[str] = None,
    set: Optional[Mapping[str, Any]] = None,
    out=None,
    threads: Optional[int] = None,
    progress: Progress = None,
) -> Dict[str, Any]:
    """``gearwhirl response``: frequency-amplitude curves (up- and down-sweeps)."""
    return _call(
        _gearwhirl.response, study, preset, set, out, threads, progress,
        param=param, from_=float(from_), to=float(to), steps=int(steps), one_way=one_way,
    )


def keys_text(preset: Optional[str] = None) -> str:
    """The text of ``gearwhirl keys [--preset NAME]`` (a TOML document with comments)."""
    return _gearwhirl.keys_text(preset)


def _flatten(d: Mapping[str, Any], prefix: str, out: Dict[str, Any]) -> None:
    for k, v in d.items():
        name = f"{prefix}{k}"
        if isinstance(v, Mapping):
            _flatten(v, name + ".", out)
        else:
            out[name] = v


def keys(preset: Optional[str] = None) -> Dict[str, Any]:
    """Every study key of a preset (default the rotor) with its default, as
    ``{"table.key": value}`` (the keys ``set={...}`` takes)."""
    tree = json.loads(_gearwhirl.toml_to_json(keys_text(preset)))
    flat: Dict[str, Any] = {}
    _flatten(tree, "", flat)
    return flat


def _docs_from_stubs() -> None:
    """``help()`` shows the stubs' docstrings (the documented keys and shapes): one source."""
    import ast

    path = os.path.join(os.path.dirname(__file__), "__init__.pyi")
    try:
        with open(path, encoding="utf-8") as f:
            tree = ast.parse(f.read())
    except (OSError, SyntaxError):
        return
    names = globals()
    for node in tree.body:
        if isinstance(node, ast.FunctionDef) and callable(names.get(node.name)):
            doc = ast.get_docstring(node)
            if doc:
                names[node.name].__doc__ = doc


_docs_from_stubs()
