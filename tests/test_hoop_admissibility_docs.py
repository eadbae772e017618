"""The top-arc hoop stress identity (docs/hoop-admissibility.md H-1) and the currency of that note's
generated section (tools/hoop_admissibility_report.py)."""

import importlib.util
import pathlib

import numpy as np
import pytest

import psarc


@pytest.mark.parametrize("case", ["silo3d", "cone3d", "silo_cone3d"])
@pytest.mark.parametrize("state", ["passive", "active"])
def test_top_arc_hoop_stress_is_rho_g_z_times_the_arc_slope(case, state):
    """(H-1): on a stress-free top arc sigma_phi = rho g z dx/dz, tensile on a concave-down arc;
    the accurate solver's field meets it to round-off (measured 7e-16)."""
    res = psarc.solve(case, method="accurate", state=state)
    top = res.field[res.field["arc"] == 0]
    z, x, th, hoop = (top[c].to_numpy() for c in ("z_m", "x_m", "theta_rad", "sigma_phi_Pa"))
    down = 1.0 if x[-1] < x[0] else -1.0  # concave down: the arc descends to the wall
    slope = -down * np.tan(np.abs(th))
    np.testing.assert_allclose(
        hoop, res.scene.gamma * z * slope, rtol=1e-12, atol=1e-9 * np.abs(hoop).max()
    )
    assert (hoop[1:] < 0.0).all() == (down > 0.0)


@pytest.mark.slow  # the tool solves grids of up to 320 cells (about 5 s)
def test_generated_section_is_up_to_date():
    path = pathlib.Path(__file__).resolve().parents[1] / "tools" / "hoop_admissibility_report.py"
    spec = importlib.util.spec_from_file_location("hoop_admissibility_report", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    assert mod.main(["--check"]) == 0


def test_the_generated_section_rule(tmp_path, capsys):
    """tools/_docsection.py, the one rule of the tools that write a docs section: the text
    around the markers is kept, ``--check`` says stale (1) or current (0), no markers is 2."""
    path = pathlib.Path(__file__).resolve().parents[1] / "tools" / "_docsection.py"
    spec = importlib.util.spec_from_file_location("_docsection", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    begin, end = "<!-- BEGIN -->", "<!-- END -->"
    doc = tmp_path / "page.md"
    doc.write_text(f"head\n{begin}\nold\n{end}\ntail\n")
    section = lambda: f"{begin}\nnew\n{end}\n"  # noqa: E731
    args = (doc, begin, end, section, "python tools/x.py")
    assert mod.main("d", *args, argv=["--check"]) == 1
    assert "page.md is stale: run python tools/x.py" in capsys.readouterr().err
    assert mod.main("d", *args, argv=[]) == 0
    assert doc.read_text() == f"head\n{begin}\nnew\n{end}\ntail\n"
    assert mod.main("d", *args, argv=["--check"]) == 0
    doc.write_text("no markers\n")
    assert mod.main("d", *args, argv=["--check"]) == 2
    assert doc.read_text() == "no markers\n"
