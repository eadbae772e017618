"""Where the equilibrium hoop stress of a 3D result leaves the Mohr-Coulomb pyramid: figures for
the docs.

Writes the generated section of ``docs/hoop-admissibility.md`` (between the ``BEGIN GENERATED`` and
``END GENERATED`` markers)::

    python tools/hoop_admissibility_report.py            # rewrite the section (about 30 s)
    python tools/hoop_admissibility_report.py --check    # exit 1 if the committed section is stale

Tables:

1. the hoop stress on the top arc against its closed form ``sigma_phi = -rho g z tan(theta)``
   (cohesionless, no surcharge), at the outermost cell and extrapolated to the wall, for the 3D
   cases at their defaults, passive and active, over the grid;
2. the silo-hopper transition band of ``silo_cone3d`` (the setting of docs/theory-3d.md 1.8):
   largest ratio of the hoop stress to the major in-plane stress below the transition, where it
   is, and the depth of the hopper over which the Mohr-Coulomb utilisation of the full state
   exceeds 1.01, over the grid; and the region below the top arc of the silo where it exceeds 1.

The utilisation is the field's ``mc_utilisation`` column
(:func:`psarc.admissibility.mc_utilisation`: the largest Mohr circle of
``(sigma_R', sigma_theta', sigma_phi')`` over the Mohr-Coulomb circle of the same centre,
effective tension counted as zero), with the field's own equilibrium hoop stress.
Exit codes: 0 written or up to date, 1 stale (``--check``), 2 usage error.
"""

from __future__ import annotations

import pathlib
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tools"))

import _docsection  # noqa: E402

import psarc  # noqa: E402
from psarc.admissibility import MC_TOLERANCE  # noqa: E402
from psarc.material import material_ratio_mohr_coulomb  # noqa: E402

DOC = ROOT / "docs" / "hoop-admissibility.md"
BEGIN = "<!-- BEGIN GENERATED: tools/hoop_admissibility_report.py (do not edit by hand) -->"
END = "<!-- END GENERATED -->"
GRID = (40, 80, 160, 320)
BAND = dict(phi_deg=35.0, phi_w_deg=20.0, half_width_m=1.5, silo_height_m=6.0, alpha_deg=30.0)


def _utilisation(res):
    """The field and its Mohr-Coulomb utilisation column (psarc.admissibility.mc_utilisation)."""
    return res.field, res.field["mc_utilisation"].to_numpy()


def top_arc_table() -> list[str]:
    rows = [
        "| case | state | cells | outermost cell: sigma_phi / (rho g z) | "
        "dx/dz of the top arc there | "
        "wall, extrapolated: sigma_phi / (rho g z_w) | dx/dz at the wall |",
        "| --- | --- | ---: | ---: | ---: | ---: | ---: |",
    ]
    for case in ("silo3d", "cone3d", "silo_cone3d"):
        for state in ("passive", "active"):
            for n in (40, 160):
                res = psarc.solve(case, method="accurate", state=state, n_cells=n)
                f = res.field
                top = f[f["arc"] == 0].sort_values("z_m")
                g = res.scene.gamma
                z, x, th, hoop = (
                    top[c].to_numpy() for c in ("z_m", "x_m", "theta_rad", "sigma_phi_Pa")
                )
                down = 1.0 if x[-1] < x[0] else -1.0  # concave down: the arc descends to the wall
                slope = -down * np.tan(np.abs(th))
                ratio = hoop / (g * z)
                # linear extrapolation of the two outermost cells in theta to the wall angle
                th_w = th[-1] + 0.5 * (th[-1] - th[-2])
                wall = ratio[-1] + (ratio[-1] - ratio[-2]) * (th_w - th[-1]) / (th[-1] - th[-2])
                rows.append(
                    f"| {case} | {state} | {n} | {ratio[-1]:.5f} | {slope[-1]:.5f} | "
                    f"{wall:.4f} | {-down * np.tan(abs(th_w)):.4f} |"
                )
    return rows


def _contiguous_arcs(flags):
    """Number of leading True entries (arcs in marching order)."""
    off = np.flatnonzero(~flags)
    return int(off[0]) if off.size else int(flags.size)


def band_table() -> list[str]:
    rows = [
        "| cells | largest sigma_phi / sigma_1 below the transition | "
        "largest sigma_phi / sigma_R | "
        "where (depth below the transition / hopper height, negative above it on the first "
        "hopper arcs; z / b) | utilisation > 1.01 down to "
        "(fraction of the hopper height below the transition) | share of the hopper field with "
        "utilisation > 1 | silo: utilisation > 1.01 from the transition up to (height / b) | "
        "silo: hoop tension below the top arc down to (depth of the wall contact / b) | "
        "silo: utilisation > 1.01 below the top arc down to (depth / b) | "
        "silo arcs with utilisation > 1.01 "
        "outside these two zones |",
        "| ---: | ---: | ---: | --- | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    for n in GRID:
        res = psarc.solve("silo_cone3d", method="accurate", n_cells=n, **BAND)
        f, U = _utilisation(res)
        x_t = res.meta["hopper_height_m"]
        b = BAND["half_width_m"]
        shape = (res.wall.shape[0], -1)  # the field is arc-major: one row of cells per arc
        U = U.reshape(shape)
        x, z = f["x_m"].to_numpy().reshape(shape), f["z_m"].to_numpy().reshape(shape)
        s_R, s_th, s_phi = (
            f[c].to_numpy().reshape(shape)
            for c in ("sigma_R_Pa", "sigma_theta_Pa", "sigma_phi_Pa")
        )
        wall_x = res.wall["x_m"].to_numpy()
        hop = wall_x <= x_t * (1.0 + 1e-12)  # hopper arcs (wall contact on the hopper wall)
        q = s_phi[hop] / np.maximum(s_R[hop], s_th[hop])
        i, j = np.unravel_index(np.argmax(q), q.shape)
        xh, zh, Uh = x[hop], z[hop], U[hop]
        over = (Uh > 1.01).any(axis=1)
        depth = (x_t - wall_x[hop][over].min()) / x_t if over.any() else 0.0
        # silo arcs, top down: hoop tension below the top arc; utilisation above 1.01 over the
        # transition
        silo = ~hop
        n_top = _contiguous_arcs((s_phi[silo] < 0.0).any(axis=1))
        top_depth = (wall_x[silo][0] - wall_x[silo][n_top - 1]) / b if n_top else 0.0
        over_s = (U[silo] > 1.01).any(axis=1)
        n_low = _contiguous_arcs(over_s[::-1])
        low_height = (wall_x[silo][::-1][n_low - 1] - x_t) / b if n_low else 0.0
        n_u = _contiguous_arcs(over_s)
        u_depth = (wall_x[silo][0] - wall_x[silo][n_u - 1]) / b if n_u else 0.0
        others = int(over_s[n_u : over_s.size - n_low].sum())
        rows.append(
            f"| {n} | {q[i, j]:.3f} | {(s_phi[hop] / s_R[hop]).max():.2f} | "
            f"{(x_t - xh[i, j]) / x_t:.4f}, {zh[i, j] / b:.4f} | {depth:.3f} | "
            f"{(Uh > 1.0 + MC_TOLERANCE).mean():.2e} | "
            f"{low_height:.3f} | {top_depth:.3f} | {u_depth:.3f} | {others} |"
        )
    return rows


def generate() -> str:
    J = material_ratio_mohr_coulomb(BAND["phi_deg"])
    lines = (
        [
            BEGIN,
            "",
            "### Table H-1: hoop stress on the top arc "
            "(cohesionless, no surcharge; accurate solver)",
            "",
            "Each case at its defaults (`psarc cases CASE`). "
            "`theta` is the arc angle of the outermost cell "
            "centre; the wall value extrapolates the two outermost cells to the wall angle.",
            "",
        ]
        + top_arc_table()
        + [
            "",
            "### Table H-2: the silo-hopper transition band "
            f"(silo_cone3d, phi {BAND['phi_deg']:g}, phi_w "
            f"{BAND['phi_w_deg']:g}, b {BAND['half_width_m']:g} m, "
            f"silo height {BAND['silo_height_m']:g} m, alpha "
            f"{BAND['alpha_deg']:g} deg, passive, accurate; J_MC = {J:.3f})",
            "",
            "The field's own equilibrium hoop stress on the cell grid "
            "(the accurate solver's field is sampled "
            "at the cell centres; the hoop stress is differentiated there).",
            "",
        ]
        + band_table()
        + ["", END]
    )
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    return _docsection.main(__doc__.split("\n\n")[0], DOC, BEGIN, END, generate,
                            "python tools/hoop_admissibility_report.py", argv)


if __name__ == "__main__":
    sys.exit(main())
