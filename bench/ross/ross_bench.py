#!/usr/bin/env python3
"""ROSS 2.3 (`ross-rotordynamics`) finite-length bearing solver against gearwhirl's.

Cases (all isoviscous, mu = 0.02 Pa s, R = 50 mm, C = 100 um, 3000 rpm):

1. Raimondi & Boyd (1958) full journal bearing, L/D = 1, 1/2, 1/4, eps = 0.2, 0.4, 0.6, 0.8
   (h0/C = 0.8 ... 0.2): one static solve at a given eccentricity. ROSS: `PlainJournal`,
   one 360-degree pad (its p = 0 line at theta = 0), journal displaced toward theta = 180 deg
   so that the p = 0 line sits on h_max, as in the Raimondi-Boyd convention; 180 x 30
   cells; ROSS drops negative pressures (half-Sommerfeld). gearwhirl: `gearwhirl bearing`
   at the same eccentricity with `raimondi-boyd` (the tables' convention) and
   `half-sommerfeld` (ROSS's), 180 x 20 (20 intervals over the half length = 180 x 40 over
   the full length).
2. Load-driven equilibrium and the eight coefficients at 60 x 10 (ROSS; gearwhirl 60 x 10
   and 180 x 20) for L/D = 1 at the Raimondi-Boyd S = 0.121 (eps = 0.6).
3. Two-axial-groove bearing of Lund & Thomsen (1978), L/D = 0.5, S = 0.580 and L/D = 1,
   S = 0.235: ROSS `PlainJournal` with two 160-degree pads (grooves at 0 and 180 deg, load
   -y), 60 cells per pad x 10; gearwhirl with two 20-degree grooves (edges at the exact angle,
   as in crates/gearwhirl/src/model/bearing/finite/published_tests.rs), Swift-Stieber, 720 x 20.

Prints, per case, S, attitude angle, coefficients (load frame, dimensionless) and the wall
time of each solver. Times are wall-clock of one call (ROSS) and the CLI's
`wall_seconds` (the study's compute, without process start and file output).

Usage: python ross_bench.py [--gearwhirl PATH] [--skip-ross] [--quick]
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time

MU = 0.02
R = 0.05
D = 2 * R
C = 100e-6
RPM = 3000.0
OMEGA = RPM * math.pi / 30.0
NREV = RPM / 60.0

# Raimondi & Boyd (1958) via Shigley Table 12-4, as in crates/gearwhirl/tests/reynolds.rs:
# (L/D, eps, S, attitude deg).
RB_ROWS = [
    (1.0, 0.2, 0.631, 74.02),
    (1.0, 0.4, 0.264, 63.10),
    (1.0, 0.6, 0.121, 50.58),
    (1.0, 0.8, 0.0446, 36.24),
    (0.5, 0.2, 2.03, 74.94),
    (0.5, 0.4, 0.779, 61.45),
    (0.5, 0.6, 0.319, 48.14),
    (0.5, 0.8, 0.0923, 33.31),
    (0.25, 0.2, 7.57, 75.18),
    (0.25, 0.4, 2.83, 60.86),
    (0.25, 0.6, 1.07, 46.72),
    (0.25, 0.8, 0.261, 31.04),
]

# Lund & Thomsen (1978) two-axial-groove rows (source and transcription: see
# published_tests.rs): (L/D, S, eps, phi, Kxx, Kxy, Kyx, Kyy, Bxx, Bxy, Byy).
LT_ROWS = [
    (0.5, 0.580, 0.477, 51.01, 2.67, 3.70, -0.78, 1.75, 6.96, 1.94, 2.40),
    (1.0, 0.235, 0.460, 49.27, 2.19, 3.57, -0.80, 1.55, 7.36, 1.89, 2.19),
]


def load_for(sommerfeld, l_over_d):
    """Load W (N) that gives S = mu N L D (R/C)^2 / W."""
    return MU * NREV * l_over_d * D * D * (R / C) ** 2 / sommerfeld


def wrap_deg(a):
    return (a + 180.0) % 360.0 - 180.0


# ----------------------------------------------------------------------------- ROSS


def ross_lubricant():
    # Equal viscosities at both reference temperatures: ROSS's viscosity law a T^b is then
    # constant (isoviscous), as in ROSS's own literature tests.
    return {
        "liquid_viscosity1": MU,
        "temperature1": 313.15,
        "liquid_viscosity2": MU,
        "temperature2": 373.15,
        "liquid_density": 860.0,
        "liquid_specific_heat": 1951.0,
        "liquid_thermal_conductivity": 0.13,
    }


def ross_bearing(cls, l_over_d, n_pad, pad_arc, n_theta, n_z, load, guess):
    from ross.units import Q_

    return cls(
        n=0,
        axial_length=l_over_d * D,
        journal_radius=R,
        radial_clearance=C,
        elements_circumferential=n_theta,
        elements_axial=n_z,
        n_pad=n_pad,
        pad_arc_length=pad_arc,
        preload=0,
        geometry="circular",
        reference_temperature=40.0,
        frequency=Q_([RPM], "RPM"),
        fxs_load=0.0,
        fys_load=-load,
        groove_factor=[0.52, 0.48][:n_pad] if n_pad == 2 else [1.0],
        lubricant=ross_lubricant(),
        sommerfeld_type=2,
        initial_guess=guess,
        method="perturbation",
        operating_type="flooded",
        oil_supply_pressure=0,
        oil_flow_v=Q_(20.0, "l/min"),
    )


def static_only_class():
    """PlainJournal whose constructor does one static solve at `initial_guess` instead of
    the equilibrium search and the coefficients (so one static solve can be timed)."""
    from ross.bearings.plain_journal import PlainJournal

    class StaticOnly(PlainJournal):
        def run_thermo_hydro_dynamic(self, speed):
            self.equilibrium_pos = list(self.initial_guess)
            self._forces(self.initial_guess, speed)

        def coefficients(self, speed):
            return ((0.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 0.0))

    return StaticOnly


def ross_static(l_over_d, eps, n_theta, n_z):
    cls = static_only_class()
    guess = [eps, math.pi]  # displacement toward 180 deg: h_max on the pad's p = 0 line
    b = ross_bearing(cls, l_over_d, 1, 360.0, n_theta, n_z, 1.0, guess)
    t = time.perf_counter()
    fx, fy = b._forces(guess, OMEGA)
    dt = time.perf_counter() - t
    w = math.hypot(fx, fy)
    s = MU * NREV * l_over_d * D * D * (R / C) ** 2 / w
    load_dir = math.degrees(math.atan2(-fy, -fx))
    att = abs(wrap_deg(180.0 - load_dir))
    return s, att, dt


def lt_frame(k, c, load):
    """ROSS bearing-frame coefficients (load along -y, rotation +theta) in the load frame
    (x along the load, y 90 deg ahead), dimensionless; same mapping as ROSS's
    test_fluid_film_literature.py: Kxx = kyy, Kxy = -kyx, Kyx = -kxy, Kyy = kxx."""
    kxx, kxy, kyx, kyy = k
    cxx, cxy, cyx, cyy = c
    ks = C / load
    cs = C * OMEGA / load
    return (
        [kyy * ks, -kyx * ks, -kxy * ks, kxx * ks],
        [cyy * cs, -cyx * cs, -cxy * cs, cxx * cs],
    )


def ross_load_driven(l_over_d, n_pad, pad_arc, n_theta, n_z, load):
    from ross.bearings.plain_journal import PlainJournal

    t = time.perf_counter()
    b = ross_bearing(PlainJournal, l_over_d, n_pad, pad_arc, n_theta, n_z, load, [0.1, -0.1])
    total = time.perf_counter() - t
    t_eq = float(list(b._exec_times.values())[0])
    t = time.perf_counter()
    k, c = b.coefficients(OMEGA)
    t_co = time.perf_counter() - t
    eps, ang = b.equilibrium_pos
    pos = math.degrees(ang)
    att = abs(wrap_deg(pos - (-90.0)))
    kl, cl = lt_frame(k, c, load)
    return eps, att, kl, cl, t_eq, t_co, total


# ------------------------------------------------------------------------ gearwhirl


def gw_study(l_over_d, cavitation, n_theta, n_axial, eps=None, load=None, grooves=None):
    lines = [
        'preset = "journal-bearing"',
        "[bearing]",
        f"radius_m = {R}",
        f"length_to_diameter = {l_over_d}",
        f"radial_clearance_m = {C}",
        f"speed_rpm = {RPM}",
        f'cavitation = "{cavitation}"',
    ]
    if load is not None:
        lines += [f"load_n = {load!r}", "load_angle_deg = -90.0"]
    else:
        lines += [f"eccentricity_ratio = {eps}", "displacement_angle_deg = -90.0"]
    for g in grooves or []:
        lines += [
            "[[bearing.grooves]]",
            f"center_deg = {g[0]}",
            f"width_deg = {g[1]!r}",
            "length_fraction = 0.999",
            "supply_pressure_pa = 0.0",
        ]
    lines += [
        "[lubricant]",
        f"viscosity_pa_s = {MU}",
        "[grid]",
        f"n_circumferential = {n_theta}",
        f"n_axial = {n_axial}",
    ]
    return "\n".join(lines) + "\n"


def gw_run(exe, study_text):
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "study.toml")
        with open(path, "w") as f:
            f.write(study_text)
        out = subprocess.run(
            [exe, "bearing", path, "--json", "--out", os.path.join(d, "out")],
            capture_output=True,
            text=True,
        )
        if out.returncode != 0:
            raise RuntimeError(f"gearwhirl bearing failed: {out.stderr.strip()}")
        v = json.loads(out.stdout)
    return v


def flat(m):
    return [m[0][0], m[0][1], m[1][0], m[1][1]]


# ----------------------------------------------------------------------------- main


def fmt(v):
    return " ".join(f"{x:6.2f}" for x in v)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--gearwhirl", default=None, help="path of the gearwhirl CLI binary")
    ap.add_argument("--skip-ross", action="store_true")
    ap.add_argument("--quick", action="store_true", help="only L/D = 1 rows of case 1")
    args = ap.parse_args()
    exe = args.gearwhirl
    do_ross = not args.skip_ross
    if do_ross:
        import ross  # noqa: F401

        print(f"ROSS {ross.__version__}")
    rows = [r for r in RB_ROWS if r[0] == 1.0] if args.quick else RB_ROWS

    print("\n== 1. Raimondi-Boyd full bearing, static solve at eps (S, attitude deg, seconds)")
    print(
        f"{'L/D':>5} {'eps':>4} | {'table S':>8} {'phi':>6} | "
        f"{'ROSS 180x30 S':>13} {'phi':>6} {'s':>6} | "
        f"{'gw RB S':>8} {'phi':>6} {'s':>7} | {'gw HS S':>8} {'phi':>6} {'s':>7}"
    )
    for ld, eps, s_tab, phi_tab in rows:
        line = f"{ld:5.2f} {eps:4.1f} | {s_tab:8.4f} {phi_tab:6.2f} | "
        if do_ross:
            s, att, dt = ross_static(ld, eps, 180, 30)
            line += f"{s:8.4f} ({100 * (s / s_tab - 1):+5.1f}%) {att:6.2f} {dt:6.2f} | "
        else:
            line += f"{'-':>13} {'-':>6} {'-':>6} | "
        if exe:
            for cav in ("raimondi-boyd", "half-sommerfeld"):
                v = gw_run(exe, gw_study(ld, cav, 180, 20, eps=eps))
                op = v.get("operating_point", v)
                line += (
                    f"{op['sommerfeld']:8.4f} {op['attitude_deg']:6.2f} "
                    f"{v['wall_seconds']:7.4f} | "
                )
        print(line, flush=True)

    print("\n== 2. Load-driven equilibrium + eight coefficients, L/D = 1, S = 0.121 (RB eps = 0.6)")
    w = load_for(0.121, 1.0)
    if do_ross:
        eps, att, kl, cl, t_eq, t_co, tot = ross_load_driven(1.0, 1, 360.0, 60, 10, w)
        print(
            f"ROSS 60x10: eps {eps:.4f} att {att:.2f}  equilibrium {t_eq:.2f} s, "
            f"coefficients {t_co:.3f} s (constructor {tot:.2f} s)"
        )
        print(f"   K {fmt(kl)}   B {fmt(cl)}")
    if exe:
        for cav in ("swift-stieber", "half-sommerfeld"):
            for n, m in ((60, 10), (180, 20)):
                v = gw_run(exe, gw_study(1.0, cav, n, m, load=w))
                op = v.get("operating_point", v)
                print(
                    f"gearwhirl {cav} {n}x{m}: eps {op['eccentricity']:.4f} "
                    f"att {op['attitude_deg']:.2f} S {op['sommerfeld']:.4f}  "
                    f"equilibrium + coefficients {v['wall_seconds']:.4f} s"
                )
                print(
                    f"   K {fmt(flat(op['stiffness_load_frame_dimensionless']))}"
                    f"   B {fmt(flat(op['damping_load_frame_dimensionless']))}"
                )

    print("\n== 3. Two-axial-groove bearing, Lund & Thomsen (1978) rows")
    for ld, s_tab, eps_tab, phi_tab, *co in LT_ROWS:
        w = load_for(s_tab, ld)
        print(f"L/D {ld}, S {s_tab}: table eps {eps_tab} phi {phi_tab}")
        print(f"   table      K {fmt(co[0:4])}   B {fmt([co[4], co[5], co[5], co[6]])}")
        if do_ross:
            eps, att, kl, cl, t_eq, t_co, _ = ross_load_driven(ld, 2, 160.0, 60, 10, w)
            print(
                f"   ROSS 2x60x10: eps {eps:.4f} att {att:.2f} "
                f"(equilibrium {t_eq:.2f} s, coefficients {t_co:.3f} s)"
            )
            print(f"              K {fmt(kl)}   B {fmt(cl)}")
        if exe:
            n = 720
            # True 20-degree grooves: their edges are cut cells at the exact angle
            # (docs/theory-bearing.md 1.3a), as in published_tests.rs.
            width = 20.0
            try:
                v = gw_run(
                    exe,
                    gw_study(
                        ld, "swift-stieber", n, 20, load=w, grooves=[(0.0, width), (180.0, width)]
                    ),
                )
            except RuntimeError as e:
                print(f"   gearwhirl {n}x20: {e}")
                continue
            op = v.get("operating_point", v)
            print(
                f"   gearwhirl {n}x20: eps {op['eccentricity']:.4f} att {op['attitude_deg']:.2f} "
                f"({v['wall_seconds']:.3f} s)"
            )
            print(
                f"              K {fmt(flat(op['stiffness_load_frame_dimensionless']))}"
                f"   B {fmt(flat(op['damping_load_frame_dimensionless']))}"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
