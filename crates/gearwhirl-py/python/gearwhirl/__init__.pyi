"""gearwhirl from Python: geared rotor-journal-bearing dynamics (type stubs).

Every function returns a dict: the command's ``--json`` summary (equal bit for bit to
``gearwhirl COMMAND ... --json``), with every list of numbers as a 1-D numpy array (float64;
int64 when all items are integers; NaN for JSON ``null``) and every list of equal-length
number lists as a 2-D float64 array. Bad input raises ``ValueError`` (the message names the
field), a failed computation ``RuntimeError`` (its status; ``.result`` holds the summary when
one was printed). ``study`` is a preset name, a study-file path, TOML text or a dict;
``set`` overrides keys as ``--set`` does. ``progress`` is ``callable(done, total)`` or
``True`` for a tqdm bar. Ctrl-C stops a seed-000 sweep or map before its next point (finished
points stay in ``out``; ``resume=True`` reuses them); other commands finish first.
"""

import os
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

Study = Union[str, os.PathLike[str], Mapping[str, Any], None]
Progress = Union[bool, Callable[[int, int], Any], None]
PathLike = Union[str, os.PathLike[str], None]
Result = Dict[str, Any]
Shard = Union[str, Tuple[int, int], None]
Float64 = npt.NDArray[np.float64]

def presets() -> List[str]:
    """The preset names of the registry (``water-gear-rotor``, ``backlash-gear-pair``,
    ``kahraman-singh``, ``journal-bearing``, ``lorenz``, ...)."""

def simulate(
    study: Study = None,
    *,
    preset: Optional[str] = None,
    set: Optional[Mapping[str, Any]] = None,
    out: PathLike = None,
    threads: Optional[int] = None,
    progress: Progress = None,
    series: bool = True,
) -> Result:
    """``gearwhirl simulate``: one operating point.

    Keys (rotor): ``status``, ``speed_ratio``, ``poincare`` = {``x_b``, ``y_b``, ``x_g``,
    ``y_g``, ``x_r``, ``y_r``: (recorded_revolutions,) float64}, ``reliable``, error
    estimates. With ``series=True`` also ``series`` = {state name (and ``tau``): (n,) float64},
    the recorded trajectory (read from ``out``, or from a temporary folder when ``out`` is
    None; the summary then has no ``files`` key)."""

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
    out: PathLike = None,
    threads: Optional[int] = None,
    progress: Progress = None,
) -> Result:
    """``gearwhirl bifurcation --param P --from A --to B --steps N``.

    ``continuation``: ``none``, ``forward``, ``backward``, ``both``. ``out`` defaults to the
    CLI's ``gearwhirl-out/bifurcation``. Keys: ``points`` (list of dicts with ``value``,
    ``status``, ``class``, ``poincare`` {component: (k,) float64}, ``mle``...), ``failures``,
    and, added here, ``values`` (steps,) float64 and ``diagram`` = {``value``, section
    components: (total section points,) float64}, the long format for a scatter plot."""

def run(
    study: Study,
    *,
    out: PathLike = None,
    resume: bool = False,
    shard: Shard = None,
    preset: Optional[str] = None,
    set: Optional[Mapping[str, Any]] = None,
    threads: Optional[int] = None,
    progress: Progress = None,
) -> Result:
    """``gearwhirl run STUDY``: every ``[[analysis]]``; keys ``analyses`` (one summary each,
    as in manifest.json) and ``out`` (the folder)."""

def map(
    study: Study,
    *,
    out: PathLike = None,
    resume: bool = False,
    shard: Shard = None,
    preset: Optional[str] = None,
    set: Optional[Mapping[str, Any]] = None,
    threads: Optional[int] = None,
    progress: Progress = None,
) -> Result:
    """``gearwhirl map STUDY``: the study's two-parameter maps (``analyses``, ``out``)."""

def merge(files: Sequence[PathLike], out: PathLike, *, progress: Progress = None) -> Result:
    """``gearwhirl merge FILES... --out OUT``: shard files (``shard-K-of-N.json``, written by
    ``run``/``map``/``bifurcation`` with ``shard="K/N"`` or ``(K, N)``) joined into exactly the
    single-machine result, data and figures; a missing, duplicated or foreign shard is a
    ``ValueError`` naming it. See ``gearwhirl.dask.run_sharded`` for Dask."""

def lyapunov(
    study: Study = None,
    *,
    spectrum: bool = False,
    separation: float = 1e-8,
    data: PathLike = None,
    column: Optional[str] = None,
    embedding: Optional[int] = None,
    delay: Optional[int] = None,
    sample_interval: Optional[float] = None,
    method: str = "rosenstein",
    preset: Optional[str] = None,
    set: Optional[Mapping[str, Any]] = None,
    out: PathLike = None,
    threads: Optional[int] = None,
    progress: Progress = None,
) -> Result:
    """``gearwhirl lyapunov``: ``mle`` (1/τ), ``mle_per_revolution``; with ``spectrum=True``
    ``spectrum`` and ``spectrum_per_revolution`` (states,) float64, ``kaplan_yorke_dimension``.
    With ``data``: a measured series (``method`` ``rosenstein`` or ``kantz``)."""

def spectrum(study: Study = None, **kw: Any) -> Result:
    """``gearwhirl lyapunov --spectrum``: the full Lyapunov spectrum (QR method)."""

def dimension(
    study: Study = None,
    *,
    data: PathLike = None,
    column: Optional[str] = None,
    embedding: Optional[int] = None,
    delay: Optional[int] = None,
    theiler: Optional[int] = None,
    radii: Optional[str] = None,
    preset: Optional[str] = None,
    set: Optional[Mapping[str, Any]] = None,
    out: PathLike = None,
    threads: Optional[int] = None,
    progress: Progress = None,
) -> Result:
    """``gearwhirl dimension``: D2. Keys ``radii``, ``correlation_sum`` (n,) float64,
    ``counts`` (n,) int64, ``local_slopes`` (k, 2) float64 (radius, slope), ``d2`` and
    ``fit_range`` (None without a plateau), ``signals`` (one such dict per signal)."""

def embed(
    study: Study = None,
    *,
    data: PathLike = None,
    column: Optional[str] = None,
    embedding: Optional[int] = None,
    delay: Optional[int] = None,
    max_dimension: int = 10,
    preset: Optional[str] = None,
    set: Optional[Mapping[str, Any]] = None,
    out: PathLike = None,
    threads: Optional[int] = None,
    progress: Progress = None,
) -> Result:
    """``gearwhirl embed``: delay and embedding-dimension suggestions."""

def equilibrium(
    study: Study = None, *, preset: Optional[str] = None, set: Optional[Mapping[str, Any]] = None,
    out: PathLike = None, threads: Optional[int] = None, progress: Progress = None,
) -> Result:
    """``gearwhirl equilibrium`` (gear pair): ``pinion`` / ``gear`` = {``eccentricity``,
    ``attitude_deg``, ``x_m``, ``y_m``}, ``effective_backlash_m``, ``wedged``, ``residual``."""

def stability(
    study: Study = None, *, preset: Optional[str] = None, set: Optional[Mapping[str, Any]] = None,
    out: PathLike = None, threads: Optional[int] = None, progress: Progress = None,
) -> Result:
    """``gearwhirl stability`` (gear pair): ``whirl_onset_rpm``, ``whirl_frequency_ratio``,
    ``scan`` (list of {``speed_rpm``, ``leading_real_part_per_s``})."""

def bearing(
    study: Study = None, *, preset: Optional[str] = None, set: Optional[Mapping[str, Any]] = None,
    out: PathLike = None, threads: Optional[int] = None, progress: Progress = None,
    fields: bool = True,
) -> Result:
    """``gearwhirl bearing`` (journal-bearing): ``sommerfeld``, ``attitude_deg``,
    ``stiffness`` / ``damping`` (2, 2) float64, flows, friction; with ``fields=True``
    ``pressure`` = {``theta_deg`` (n_theta,), ``z_m`` (n_axial,), ``pressure_pa``,
    ``contact_pressure_pa`` (n_theta, n_axial)} and ``midplane`` (1-D arrays)."""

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
    out: PathLike = None,
    threads: Optional[int] = None,
    progress: Progress = None,
) -> Result:
    """``gearwhirl response`` (gear pair ``pinion_speed_rpm`` / ``input_torque_nm``,
    Kahraman-Singh ``frequency_ratio``): up- and down-sweep curves."""

def keys(preset: Optional[str] = None) -> Dict[str, Any]:
    """Every study key of a preset with its default, ``{"table.key": value}``."""

def keys_text(preset: Optional[str] = None) -> str:
    """The text of ``gearwhirl keys [--preset NAME]``."""

def load_npy_series(folder: Union[str, os.PathLike[str]], stem: str) -> Dict[str, Float64]:
    """``<stem>-series.npy`` of an output folder as ``{column: (n,) float64}``."""

def load_csv(path: Union[str, os.PathLike[str]]) -> Dict[str, Float64]:
    """A gearwhirl CSV table as ``{column: (n,) float64}``."""
