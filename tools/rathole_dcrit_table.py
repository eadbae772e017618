"""Rat-hole critical diameter of the PSA face criterion beside Jenike's, and its verification.

Writes the generated section of ``docs/rathole.md`` (between the ``BEGIN GENERATED`` and
``END GENERATED`` markers; the hand-written derivation around it is kept)::

    python tools/rathole_dcrit_table.py            # rewrite the section (about 20 s)
    python tools/rathole_dcrit_table.py --check    # exit 1 if the committed section is stale

Tables:

1. ``D_crit rho g / sigma_c`` of :func:`psarc.rathole.critical_diameter` for phi 30 to 60 deg and
   two wall frictions in a hopper of half-angle 20 deg: for the flattest hole the model supports
   (``a_r`` just below ``alpha - beta_a``) and for a 5 deg hole, beside Jenike's ``G(phi)``
   (:func:`psarc.rathole.jenike_G_leung_2019`);
2. a given hopper (H 3 m, outlet radius 0.1 m, alpha 20 deg, phi 40, phi_w 20, rho 1000): the
   smallest standing top diameter against cohesion, beside Jenike's ``D_f``;
3. the closed form (R-2) of the face hoop stress against the solved fields of both solvers over
   the grid (J = 1 and the Mohr-Coulomb J), at the reference rat-hole example.

Exit codes: 0 written or up to date, 1 stale (``--check``), 2 usage error.
"""

from __future__ import annotations

import math
import pathlib
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tools"))

import _docsection  # noqa: E402

import psarc  # noqa: E402
from psarc.loads import unconfined_yield_strength  # noqa: E402
from psarc.rathole import (  # noqa: E402
    EXAMPLE,
    critical_diameter,
    face_table,
    jenike_critical_diameter,
    jenike_G_leung_2019,
    largest_half_angle_deg,
)

DOC = ROOT / "docs" / "rathole.md"
BEGIN = "<!-- BEGIN GENERATED: tools/rathole_dcrit_table.py (do not edit by hand) -->"
END = "<!-- END GENERATED -->"
ALPHA = 20.0
PHIS = (30.0, 35.0, 40.0, 45.0, 50.0, 55.0, 60.0)
PHI_WS = (10.0, 20.0)


def _g(x, d=3):
    return f"{x:.{d}g}"


def dcrit_table() -> list[str]:
    rho, g, c = 1000.0, 9.81, 1000.0  # D_crit rho g / sigma_c is independent of them (scaling)
    rows = [
        "| phi [deg] | phi_w [deg] | Jenike G(phi) | largest a_r [deg] | PSA, flattest hole | "
        "PSA, a_r = 5 deg | flattest / G |",
        "| ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    for phi_w in PHI_WS:
        for phi in PHIS:
            sc = unconfined_yield_strength(c, phi)
            kw = dict(
                phi_deg=phi, phi_w_deg=phi_w, rho_kg_m3=rho, cohesion_Pa=c, alpha_deg=ALPHA, g=g
            )
            a_max = largest_half_angle_deg(phi, phi_w, ALPHA)
            flat = (
                critical_diameter(rathole_half_angle_deg=a_max * (1.0 - 1e-9), **kw) * rho * g / sc
            )
            five = (
                (critical_diameter(rathole_half_angle_deg=5.0, **kw) * rho * g / sc)
                if a_max > 5.0
                else None
            )
            G = float(jenike_G_leung_2019(phi))
            rows.append(
                f"| {phi:g} | {phi_w:g} | {G:.3f} | {a_max:.2f} | {flat:.3f} | "
                f"{'-' if five is None else f'{five:.3f}'} | {flat / G:.3f} |"
            )
    return rows


def hopper_table() -> list[str]:
    kw = dict(phi_deg=40.0, phi_w_deg=20.0, rho_kg_m3=1000.0, alpha_deg=20.0)
    H, b_o = 3.0, 0.1
    d_max = 2.0 * (
        b_o
        + (H - b_o / math.tan(math.radians(20.0)))
        * math.tan(math.radians(largest_half_angle_deg(40.0, 20.0, 20.0)))
    )
    rows = [
        "Largest hole the model supports in this hopper (flattest face): "
        f"top diameter {d_max:.3f} m.",
        "",
        "| cohesion [kPa] | sigma_c [kPa] | PSA: smallest standing top diameter [m] | "
        "Jenike D_f [m] (largest standing) |",
        "| ---: | ---: | ---: | ---: |",
    ]
    for c in (2e3, 5e3, 8e3, 10e3, 15e3, 30e3):
        sc = unconfined_yield_strength(c, 40.0)
        try:
            d = f"{critical_diameter(cohesion_Pa=c, height_m=H, outlet_half_width_m=b_o, **kw):.3f}"
        except ValueError:
            d = "none (no hole stands)"
        rows.append(
            f"| {c / 1e3:g} | {sc / 1e3:.2f} | {d} | "
            f"{jenike_critical_diameter(40.0, c, 1000.0):.3f} |"
        )
    return rows


def _face_errors(method, n, J):
    ft = face_table(psarc.solve("rathole3d", method=method, n_cells=n, J=J, **EXAMPLE))
    z = ft["z_m"].to_numpy()
    sel = z <= z[0] - 0.25 * (z[0] - z[-1])
    exact = ft["sigma_phi_exact_Pa"][sel]
    return float(np.abs(ft["sigma_phi_field_Pa"][sel] - exact).max() / np.abs(exact).max())


def convergence_table() -> list[str]:
    rows = [
        "| field | method | 10 cells | 20 | 40 (default) | 80 | 160 |",
        "| --- | --- | ---: | ---: | ---: | ---: | ---: |",
    ]
    for J, label in (
        (1.0, "J = 1 (the criterion's field)"),
        (None, "J = J_MC (the model's field)"),
    ):
        for method in ("explicit", "accurate"):
            cells = []
            for n in (10, 20, 40, 80, 160):
                cells.append(
                    "-" if method == "accurate" and n > 80 else f"{_face_errors(method, n, J):.1e}"
                )
            rows.append(f"| {label} | {method} | " + " | ".join(cells) + " |")
    ft = face_table(psarc.solve("rathole3d", method="accurate", **EXAMPLE))
    rho0 = face_table(psarc.solve("rathole3d", method="accurate", **dict(EXAMPLE, rho_kg_m3=1e-6)))
    rows += [
        "",
        "Model's own field (J_MC) at the example: the face index `sigma_phi / sigma_c` runs from "
        f"{ft['index_model'].min():.3g} to {ft['index_model'].max():.3g} along the face; "
        "for a weightless "
        f"solid (rho = 1e-6) from {rho0['index_model'].min():.3g} to "
        f"{rho0['index_model'].max():.3g}. "
        f"The criterion's index (J = 1) at the example: {ft['index'].max():.3g} "
        "at the top of the face "
        f"(diameter {2 * ft['z_m'].iloc[0]:.3f} m, rat-hole half-angle "
        f"{psarc.solve('rathole3d', **EXAMPLE).meta['rathole_half_angle_deg']:.3f} deg).",
    ]
    return rows


def generate() -> str:
    lines = (
        [
            BEGIN,
            "",
            "### Table R-1: D_crit rho g / sigma_c, PSA face criterion against Jenike "
            f"(hopper half-angle {ALPHA:g} deg)",
            "",
            "PSA: the largest diameter at the top of the face at which a field of the model's form "
            "stays "
            "within the strength at the face, (R-6), "
            "for the flattest conical hole the model supports "
            "and "
            "for a 5 deg hole. Jenike: G(phi) of the cubic fit (section R-7). "
            "Both stand below the tabulated value.",
            "",
        ]
        + dcrit_table()
        + [
            "",
            "### Table R-2: a given hopper "
            "(H 3 m, outlet radius 0.1 m, alpha 20, phi 40, phi_w 20 deg, "
            "rho 1000 kg/m3)",
            "",
            "The hole runs from the outlet edge to the given diameter at the height of the top of "
            "the wall; "
            "`critical_diameter(height_m=..., outlet_half_width_m=...)`. "
            "PSA: holes wider than the value stand "
            "(flatter faces); Jenike: holes narrower than D_f stand.",
            "",
        ]
        + hopper_table()
        + [
            "",
            "### Table R-3: the closed form (R-2) against the solved fields",
            "",
            "Largest difference between the face hoop stress of the solved field (equilibrium "
            "hoop stress of the two innermost cells, extrapolated to the face: `face_table`) and "
            "(R-2), over the face below its top quarter, relative to the largest value there; "
            "the reference rat-hole example (phi 40, phi_w 20, alpha 20 deg, "
            "H 3 m, outlet radius 0.1 m, top diameter 1 m, c 2 kPa, rho 1000).",
            "",
        ]
        + convergence_table()
        + ["", END]
    )
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    return _docsection.main(__doc__.splitlines()[0], DOC, BEGIN, END, generate,
                            "python tools/rathole_dcrit_table.py", argv)


if __name__ == "__main__":
    sys.exit(main())
