"""The seed-000 speed sweep at film Levels 0, 1 and 2 on one sheet, and the comparison table.

    python scripts/film-levels.py OUT      (OUT holds short-capone/, level-1/, level-2/: the
                                            `gearwhirl run examples/seed000-film-levels.toml`
                                            output of each level; scripts/film-levels.sh makes
                                            them)

Writes OUT/film-levels.png (three bifurcation diagrams of the journal x_j over s, one per level,
points coloured by their response class, sweep points that did not finish marked at the top)
and OUT/film-levels.md (per speed ratio: class and x_j range of each level), and prints the
table. Needs numpy and matplotlib.
"""

import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

LEVELS = [("short-capone", "Level 0 (Capone short bearing)"),
          ("level-1", "Level 1 (average Reynolds, rough, local turbulence)"),
          ("level-2", "Level 2 (Level 1 + elastic bush, E = 780 MPa)")]
COLOURS = {"period-1": "tab:blue", "period-2": "tab:green", "period-3": "tab:olive",
           "period-4": "tab:cyan", "quasi-periodic": "tab:orange", "non-periodic": "tab:purple",
           "chaotic": "tab:red"}


def read(folder):
    with open(os.path.join(folder, "bifurcation-s-status.csv"), newline="") as f:
        status = list(csv.DictReader(f))
    with open(os.path.join(folder, "bifurcation-s.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    section = {}
    for r in rows:
        section.setdefault(round(float(r["value"]), 6), []).append(float(r["x_j"]))
    return status, section


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "gearwhirl-out/film-levels"
    data = {k: read(os.path.join(out, k)) for k, _ in LEVELS}
    fig, axes = plt.subplots(len(LEVELS), 1, figsize=(8, 9), sharex=True)
    for ax, (key, title) in zip(axes, LEVELS):
        status, section = data[key]
        failed = []
        for st in status:
            v = round(float(st["value"]), 6)
            if st["status"] not in ("ok", "stopped"):
                failed.append(v)
                continue
            y = section.get(v, [])
            ax.plot([v] * len(y), y, ".", ms=2.5, color=COLOURS.get(st["class"], "k"))
        if failed:
            top = ax.get_ylim()[1]
            ax.plot(failed, [top] * len(failed), "x", color="k", ms=5, label="did not finish")
            ax.legend(loc="lower right", fontsize=8)
        ax.set_title(title, fontsize=10)
        ax.set_ylabel("x_j / C (section)")
    axes[-1].set_xlabel("speed ratio s = ω/ω_n")
    present = {st["class"] for status, _ in data.values() for st in status}
    handles = [plt.Line2D([], [], ls="", marker="o", color=c, label=n)
               for n, c in COLOURS.items() if n in present]
    fig.legend(handles=handles, loc="upper center", ncol=len(handles) or 1, fontsize=8,
               frameon=False)
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    png = os.path.join(out, "film-levels.png")
    fig.savefig(png, dpi=130)

    lines = ["| s | " + " | ".join(t.split(" (")[0] for _, t in LEVELS) + " |",
             "|---|" + "---|" * len(LEVELS)]
    values = [round(float(st["value"]), 6) for st in data[LEVELS[0][0]][0]]
    for i, v in enumerate(values):
        cells = []
        for key, _ in LEVELS:
            status, section = data[key]
            st = status[i]
            if st["status"] not in ("ok", "stopped"):
                cells.append(f"{st['status']}")
                continue
            y = np.array(section.get(v, [np.nan]))
            cells.append(f"{st['class']}, x_j {y.min():+.3f} … {y.max():+.3f}")
        lines.append(f"| {v:.1f} | " + " | ".join(cells) + " |")
    table = "\n".join(lines) + "\n"
    with open(os.path.join(out, "film-levels.md"), "w", encoding="utf-8") as f:
        f.write(table)
    print(table)
    print(f"figure: {png}")


if __name__ == "__main__":
    main()
