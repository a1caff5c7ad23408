#!/usr/bin/env python3
"""Redraw wingbeat results in Python from the files `wingbeat export` writes.

    wingbeat export SWEEP --what tables --table global-minima --out sweep/
    wingbeat export WAKE --what field --format vtu --out wake/field-0.vtu
    python3 examples/plot_results.py sweep/global-minima.csv wake/field-0.vtu out/

Reads the power curve with pandas (one row per speed: `condition_speed_ms`,
`power_w`; docs/formats.md#tables) and one field plane with meshio (every
grid of the wake case in one `.vtu`, told apart by the point data `plane` and
`phase`; docs/formats.md#vtk-xml), and draws them with matplotlib:
OUT/power-curve.png and OUT/wake-plane.png. Prints one line per figure.

Needs pandas, matplotlib and meshio (`pip install pandas matplotlib meshio`).
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # no display on a compute server
import matplotlib.pyplot as plt
import meshio
import numpy as np
import pandas as pd


def power_curve(csv_path: Path, out: Path) -> str:
    table = pd.read_csv(csv_path)
    curve = table.dropna(subset=["power_w"]).sort_values("condition_speed_ms")
    v, p = curve["condition_speed_ms"], curve["power_w"]
    fig, ax = plt.subplots(figsize=(3.5, 2.6), dpi=150)
    ax.plot(v, p, "o-")
    ax.set_xlabel("flight speed V (m/s)")
    ax.set_ylabel("mechanical power P (W)")
    fig.tight_layout()
    fig.savefig(out / "power-curve.png")
    i = int(np.argmin(p.to_numpy()))
    return f"power curve: {len(curve)} speeds, lowest P = {p.iloc[i]:.6g} W at V = {v.iloc[i]:g} m/s"


def wake_plane(vtu_path: Path, out: Path, plane: int = 0) -> str:
    mesh = meshio.read(vtu_path)
    # Scalars per node, flat (meshio may give them as n × 1 columns).
    planes = np.ravel(mesh.point_data["plane"])
    phases = np.ravel(mesh.point_data["phase"])
    phase = np.min(phases[planes == plane])
    pick = (planes == plane) & (phases == phase)
    y, z = mesh.points[pick, 1], mesh.points[pick, 2]
    omega = np.ravel(mesh.point_data["vorticity_x_per_s"])[pick]
    fig, ax = plt.subplots(figsize=(3.5, 3.0), dpi=150)
    limit = float(np.max(np.abs(omega))) or 1.0
    shown = ax.tricontourf(y, z, omega, levels=21, cmap="RdBu_r", vmin=-limit, vmax=limit)
    fig.colorbar(shown, label="ω_x (1/s)")
    ax.set_aspect("equal")
    ax.set_xlabel("y0 (m)")
    ax.set_ylabel("z0 (m)")
    x = mesh.points[pick, 0][0]
    ax.set_title(f"plane x = {x:g} m, phase {phase:g}")
    fig.tight_layout()
    fig.savefig(out / "wake-plane.png")
    return f"wake plane {plane}: x = {x:g} m, phase {phase:g}, {int(pick.sum())} nodes, max |ω_x| = {limit:.6g} 1/s"


def main() -> None:
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    out = Path(sys.argv[3])
    out.mkdir(parents=True, exist_ok=True)
    print(power_curve(Path(sys.argv[1]), out))
    print(wake_plane(Path(sys.argv[2]), out))


if __name__ == "__main__":
    main()
