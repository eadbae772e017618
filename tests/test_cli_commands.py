"""Tests of the psarc subcommands other than ``run``: help, cases, example, compare,
compare-data, sweep, diff-legacy; and of psarc.output.files (atomic writes, units in headers)."""
from __future__ import annotations

import contextlib
import io
import math
import re
import sys

import numpy as np
import pandas as pd
import pytest

import psarc
from psarc import cli
from psarc.output import files as pio

COMMANDS = [[], ["cases"], ["run"], ["example"], ["compare"], ["compare-data"], ["sweep"],
            ["diff-legacy"]]


def run(*args, stdin: str = ""):
    """``psarc.cli.main`` in-process: ``(exit status, stdout, stderr)``."""
    out, err = io.StringIO(), io.StringIO()
    saved = sys.stdin
    sys.stdin = io.StringIO(stdin)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            rc = cli.main([str(a) for a in args])
    finally:
        sys.stdin = saved
    return rc, out.getvalue(), err.getvalue()


def table(path):
    return pio.read_csv(path)[1].rename(columns=pio.library_column)


# ---- help and cases ----------------------------------------------------------------------
def _first_unit_after(text: str, token: str):
    """Units in brackets first following each occurrence of ``token`` (a whole word)."""
    units = []
    for m in re.finditer(rf"(?<![\w-]){re.escape(token)}(?![\w-])", text):
        b = re.search(r"\[([^\]]*)\]", text[m.end():])
        if b:
            units.append(b.group(1))
    return units


@pytest.mark.parametrize("command", COMMANDS, ids=lambda c: " ".join(c) or "psarc")
def test_help_of_every_command_lists_the_unit_of_every_parameter(command):
    rc, out, _ = run(*command, "--help")
    assert rc == 0
    text = " ".join(out.split())
    for mod in psarc.CASES.values():
        for p in mod.PARAMS:
            found = (_first_unit_after(text, "--" + p.name.replace("_", "-"))
                     + _first_unit_after(text, p.name))
            assert p.unit in found, f"{' '.join(command)} --help: no [{p.unit}] for {p.name}"


def test_cases_lists_every_parameter_with_unit_default_and_range():
    rc, out, _ = run("cases")
    assert rc == 0
    for case, mod in psarc.CASES.items():
        assert f"{case}: {mod.TITLE}" in out
        block = out.split(f"{case}: ")[1].split("\n\n")[0]
        for p in mod.PARAMS:
            row = next(line for line in block.splitlines() if line.split()[:1] == [p.name])
            assert f" {p.unit} " in row and p.range_text() in row


def test_unknown_command_and_option_are_usage_errors():
    rc, out, err = run("frobnicate")
    assert rc == 2 and "frobnicate" in err and len(err.strip().splitlines()) == 1
    rc, out, err = run("run", "silo2d", "--defaults", "--alpha-deg", "20")
    assert rc == 2 and "alpha_deg" in err and len(err.strip().splitlines()) == 1


# ---- example ------------------------------------------------------------------------------
def test_example_writes_csvs_and_pngs_and_refuses_to_overwrite(tmp_path):
    out = tmp_path / "ex"
    rc, stdout, err = run("example", "--out", out, "--n-cells", "8")
    assert rc == 0, err
    for case, params in cli.EXAMPLE:
        res = psarc.solve(case, n_cells=8, **params)
        for name, expected in (("wall", res.wall), ("field", res.field)):
            path = out / f"{case}_{name}.csv"
            header, df = pio.read_csv(path)
            assert header[0] == f"program: psarc {psarc.__version__} (psarc example)"
            assert "method: explicit" in header
            units = {p.name: p.unit for p in psarc.CASES[case].PARAMS}
            for k, v in params.items():
                assert f"input: {k} = {pio.format_value(v)} [{units[k]}]" in header
            assert all("[" in c for c in df.columns if c not in ("arc", "cell"))  # units
            got = df.rename(columns=pio.library_column)
            for col in expected.columns:  # exact: repr precision round-trips
                np.testing.assert_array_equal(got[col].to_numpy(float),
                                              expected[col].to_numpy(float))
        for name in ("wall", "field"):
            assert (out / f"{case}_{name}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        cmp = table(out / f"{case}_compare.csv")
        assert any(c.startswith("sigma_w_janssen" if case == "silo2d" else "sigma_w_enstad")
                   for c in cmp.columns)
    assert sorted(p.name for p in out.iterdir()) == sorted(
        f"{c}_{k}" for c, _ in cli.EXAMPLE
        for k in ("wall.csv", "field.csv", "compare.csv", "wall.png", "field.png"))
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    rc, _, err = run("example", "--out", out, "--n-cells", "8")
    assert rc == 2 and "exists" in err and "--force" in err
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


@pytest.mark.slow
def test_example_rerun_with_force_gives_the_same_bytes(tmp_path):
    # No timestamps anywhere (CSV provenance, PNG metadata): a rerun is byte-identical.
    rc, _, err = run("example", "--out", tmp_path, "--n-cells", "8")
    assert rc == 0, err
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    rc, _, err = run("example", "--out", tmp_path, "--n-cells", "8", "--force")
    assert rc == 0, err
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before


# ---- compare ------------------------------------------------------------------------------
def test_compare_silo_puts_janssen_beside_psa_with_the_same_inputs(tmp_path):
    rc, out, err = run("compare", "silo2d", "--n-cells", "8", "--phi-w-deg", "25",
                       "--out", tmp_path)
    assert rc == 0, err
    cmp = table(tmp_path / "silo2d_compare.csv")
    assert (tmp_path / "silo2d_compare.png").read_bytes()[:4] == b"\x89PNG"
    from psarc.classical import janssen, rankine_K

    ref = janssen(10.0 - cmp["x_m"].to_numpy(), rho_kg_m3=1000.0, half_width_m=1.0,
                  phi_w_deg=25.0, K=rankine_K(30.0, "passive"), geometry="plane")
    np.testing.assert_allclose(cmp["sigma_w_janssen_Pa"], ref["sigma_w_Pa"], rtol=1e-12)
    # Deep silo: both tend to the exact equilibrium limit rho g b / tan(phi_w)
    # (docs/theory.md 7.1); Janssen's decay length b/(K mu) = 0.71 m, so at H = 10 m the remainder
    # is
    # exp(-14) ~ 1e-6: rtol 1e-4 leaves room for the march's own approach.
    limit = 1000.0 * 9.81 * 1.0 / math.tan(math.radians(25.0))
    np.testing.assert_allclose(cmp["sigma_w_psa_Pa"].iloc[-1], limit, rtol=1e-4)
    np.testing.assert_allclose(cmp["sigma_w_janssen_Pa"].iloc[-1], limit, rtol=1e-4)


def test_compare_deep_silo_en1991_4_and_psa_reach_the_equilibrium_limit(tmp_path):
    # Active (filling) state, H = 60 b: EN 1991-4's filling pressure (Janssen form, z0 =
    # b / (K mu) = 5.0 m with K = 1.1 (1 - sin 30 deg)) is within exp(-12) = 6e-6 of
    # rho g b / tan(phi_w); the PSA active decay length is longer (docs/theory.md 7.1), hence
    # rtol 1e-3 for it (measured 2e-4 at n_cells 8).
    rc, _, err = run("compare", "silo2d", "--n-cells", "8", "--height-m", "60", "--state", "active",
                     "--out", tmp_path)
    assert rc == 0, err
    cmp = table(tmp_path / "silo2d_compare.csv")
    limit = 1000.0 * 9.81 * 1.0 / math.tan(math.radians(20.0))
    np.testing.assert_allclose(cmp["sigma_w_en1991_4_Pa"].iloc[-1], limit, rtol=1e-4)
    np.testing.assert_allclose(cmp["sigma_w_psa_Pa"].iloc[-1], limit, rtol=1e-3)
    # Passive (discharge) state of a slender silo: EN 1991-4 5.2.2.1 multiplies the filling
    # traction by C_w = 1.10, and the deep filling traction is rho g b (exact equilibrium).
    rc, _, err = run("compare", "silo3d", "--n-cells", "8", "--height-m", "60", "--out", tmp_path)
    assert rc == 0, err
    cmp = table(tmp_path / "silo3d_compare.csv")
    np.testing.assert_allclose(cmp["tau_w_en1991_4_Pa"].iloc[-1], 1.10 * 1000.0 * 9.81 * 0.5,
                               rtol=1e-6)


def test_compare_silo_above_hopper_loads_the_hopper_with_the_silo_transition_stress():
    from psarc.classical import janssen, rankine_K, walker_1966
    from psarc.compare import comparison_table

    res = psarc.solve("silo_wedge2d", n_cells=8)
    cmp, notes = comparison_table(res)
    silo = (res.wall["section"] == "silo").to_numpy()
    assert cmp.loc[silo, "sigma_w_janssen_Pa"].notna().all()
    assert cmp.loc[~silo, "sigma_w_janssen_Pa"].isna().all()
    assert cmp.loc[silo, "sigma_w_slice_Pa"].isna().all()
    assert cmp["sigma_w_en1991_4_Pa"].notna().all()  # EN 1991-4: silo and hopper rows
    p = res.inputs
    h_h = res.meta["hopper_height_m"]
    top = janssen([p["silo_height_m"]], rho_kg_m3=1000.0, half_width_m=p["half_width_m"],
                  phi_w_deg=p["phi_w_deg"], K=rankine_K(p["phi_deg"], "passive"))["sigma_v_Pa"]
    hop = res.wall.loc[~silo]
    ref = walker_1966(np.clip(hop["x_m"], 0, h_h), alpha_deg=p["alpha_deg"],
                      phi_w_deg=p["phi_w_deg"], rho_kg_m3=1000.0, height_m=h_h, m=0,
                      phi_deg=p["phi_deg"],
                      sigma_top_Pa=float(top.iloc[0]))
    np.testing.assert_allclose(cmp.loc[~silo, "sigma_w_slice_Pa"], ref["sigma_w_Pa"], rtol=1e-12)


def test_compare_hopper_jenike_field_is_proportional_to_r():
    # Jenike's radial stress field: sigma_w = rho g r s_w (...), exactly linear in r.
    from psarc.compare import comparison_table

    res = psarc.solve("cone3d", n_cells=8)
    cmp, _ = comparison_table(res)
    ratio = cmp["sigma_w_jenike_Pa"].to_numpy()[1:] / res.wall["r_m"].to_numpy()[1:]
    np.testing.assert_allclose(ratio, ratio[0], rtol=1e-12)


def test_compare_hopper_active_state_notes_what_does_not_apply():
    rc, out, err = run("compare", "wedge2d", "--n-cells", "8", "--state", "active", "--rows", "3")
    assert rc == 0
    assert "passive" in err and "enstad" not in out.lower()
    rc, out, err = run("compare", "cone3d", "--n-cells", "8", "--rows", "3")
    assert rc == 0 and "sigma_w_enstad [Pa]" in out and "sigma_w_slice [Pa]" in out


# ---- compare-data -------------------------------------------------------------------------
def test_compare_data_reproduces_a_hand_computed_t_statistic(tmp_path):
    res = psarc.solve("silo2d", n_cells=8, height_m=5.0)
    rows = res.wall.iloc[[5, 10, 20, 30, 40]]
    # Measured = model x (1 + e) with a fixed, made-up error pattern.
    e = np.array([0.05, -0.02, 0.08, 0.01, 0.04])
    sig_meas = rows["sigma_w_Pa"].to_numpy() * (1 + e)
    tau_meas = rows["tau_w_Pa"].to_numpy() * (1 - e)
    data = pd.DataFrame({"height [m]": rows["x_m"], "sigma_w [kPa]": sig_meas / 1e3,
                         "tau_w [kPa]": tau_meas / 1e3})
    path = tmp_path / "data.csv"
    path.write_text("# made-up measurements\n" + data.to_csv(index=False, float_format="%.17g"))
    rc, out, err = run("compare-data", "silo2d", "--data", path, "--n-cells", "8",
                       "--height-m", "5", "--alpha", "1e-9")
    assert rc == 0, err
    (tmp_path / "t.csv").write_text(out)
    got = table(tmp_path / "t.csv").set_index("quantity")
    for q, meas in (("sigma_w", sig_meas), ("tau_w", tau_meas)):
        d = meas - rows[f"{q}_Pa"].to_numpy()
        n = d.size
        mean = sum(d) / n
        sd = math.sqrt(sum((di - mean) ** 2 for di in d) / (n - 1))
        t = mean / (sd / math.sqrt(n))
        # rtol 1e-9: the kPa round trip through the CSV changes the data by ~1e-16 relative.
        np.testing.assert_allclose(got.loc[q, "t"], t, rtol=1e-9)
        assert got.loc[q, "dof"] == n - 1
        assert 0.0 < got.loc[q, "p_value"] < 1.0
    # A significance level above both p-values: exit 1 (a check failed).
    rc, _, err = run("compare-data", "silo2d", "--data", path, "--n-cells", "8", "--height-m", "5",
                     "--alpha", "0.999")
    assert rc == 1 and "differ significantly" in err


@pytest.mark.parametrize("text, named", [
    ("height,sigma_w [kPa]\n1,2\n2,3\n", "height"),           # no unit
    ("x [m],sigma_w [psi]\n1,2\n2,3\n", "psi"),               # unknown unit
    ("x [m],sigma_w [kPa]\n1,2\n2,oops\n", "oops"),           # not a number
    ("x [m],p [kPa]\n1,2\n2,3\n", "wall normal stress"),      # no stress column
    ("x [m],sigma_w [kPa]\n1,2\n99,3\n", "99"),               # outside the wall
])
def test_compare_data_bad_files_exit_2(tmp_path, text, named):
    path = tmp_path / "d.csv"
    path.write_text(text)
    rc, out, err = run("compare-data", "silo2d", "--data", path, "--n-cells", "8")
    assert rc == 2 and named in err and len(err.strip().splitlines()) == 1 and out == ""


# ---- sweep --------------------------------------------------------------------------------
def test_sweep_writes_one_summary_row_per_point(tmp_path):
    path = tmp_path / "sweep.csv"
    rc, out, err = run("sweep", "wedge2d", "--param", "alpha_deg=10:30:3", "--param",
                       "state=passive,active", "--n-cells", "8", "--out", path)
    assert rc == 0, err
    assert err == ""  # not a terminal: no progress bar
    header, _ = pio.read_csv(path)
    assert "sweep: alpha_deg=10:30:3; state=passive,active" in header
    df = table(path)
    assert len(df) == 6
    for _, row in df.iterrows():
        res = psarc.solve("wedge2d", n_cells=8, alpha_deg=row["alpha_deg"], state=row["state"])
        assert row["sigma_w_max_Pa"] == res.wall["sigma_w_Pa"].max()
        assert row["vertical_force_last_N"] == res.wall["vertical_force_N"].iloc[-1]
    rc, _, err = run("sweep", "wedge2d", "--param", "alpha_deg=10:30:3", "--out", path)
    assert rc == 2 and "sweep.csv" in err


def test_sweep_with_an_invalid_value_exits_2_and_writes_nothing(tmp_path):
    # a value outside its parameter's range is an input error; a point the model refuses
    # (phi_w_deg > phi_deg) is a row with its reason (tests/test_sweep.py)
    path = tmp_path / "s.csv"
    rc, out, err = run("sweep", "silo2d", "--param", "phi_w_deg=10:100:4", "--n-cells", "8",
                       "-o", path)
    assert rc == 2 and "phi_w_deg[3]: phi_w_deg must be in [0, 89] [deg], got 100.0" in err
    assert not path.exists()
    rc, out, err = run("sweep", "silo2d", "--param", "phi_w_deg=10:x:4")
    assert rc == 2 and "phi_w_deg" in err


# ---- material, diff-legacy ------------------------------------------------------------------
def test_material_from_the_en1991_4_table():
    from psarc.classical.materials import material

    rc, out, err = run("run", "silo2d", "--defaults", "--material", "Cement", "--n-cells", "8",
                       "--wall-type", "D1")
    solid = material("Cement")
    expected = dict(phi_deg=solid.phi_im_deg, rho_kg_m3=solid.gamma_upper_kN_m3 * 1e3 / 9.81,
                    phi_w_deg=math.degrees(math.atan(solid.mu_m("D1"))))
    assert expected["phi_w_deg"] < expected["phi_deg"]   # Table E.1: 30 deg, atan(0.40)
    assert rc == 0, err
    assert "material: Cement" in out
    for k, v in expected.items():
        assert f"input: {k} = {pio.format_value(float(v))} [" in out
    rc, out, err = run("run", "silo2d", "--defaults", "--material", "kryptonite")
    assert rc == 2 and "kryptonite" in err and len(err.strip().splitlines()) == 1


def test_material_whose_wall_is_rougher_than_the_solid_is_refused():
    # Table E.1, powdered coal on a rough wall (D3): atan(mu_m) above phi_im = 27 deg.
    from psarc.classical.materials import material

    solid = material("Coal, powdered")
    assert math.degrees(math.atan(solid.mu_m("D3"))) > solid.phi_im_deg
    rc, _, err = run("run", "silo2d", "--defaults", "--material", "Coal, powdered",
                     "--wall-type", "D3")
    assert rc == 2 and "phi_w_deg" in err and len(err.strip().splitlines()) == 1


def test_diff_legacy_of_a_case_without_a_qbasic_program_is_an_input_error(tmp_path):
    # legacy_qb64/ has one program per single-section case; the vessels have none.
    assert "silo_wedge2d" in psarc.CASES
    answers = tmp_path / "a.txt"
    answers.write_text("\n")
    rc, _, err = run("diff-legacy", tmp_path / "x.out", "--case", "silo_wedge2d", "--answers",
                     answers)
    assert rc == 2 and "silo_wedge2d" in err and len(err.strip().splitlines()) == 1


# ---- psarc.output.files
# -----------------------------------------------------------------------------
@pytest.mark.parametrize("name, header", [("sigma_w_Pa", "sigma_w [Pa]"), ("x_m", "x [m]"),
                                          ("theta_rad", "theta [rad]"), ("eta", "eta [-]"),
                                          ("arc", "arc"), ("rho_kg_m3", "rho [kg/m3]")])
def test_unit_columns_round_trip(name, header):
    assert pio.unit_column(name) == header
    assert pio.library_column(header) == name
    assert pio.library_column(pio.unit_column("vertical_force_N", "N/m")) == "vertical_force_N"


def test_atomic_write_refuses_existing_files(tmp_path):
    path = tmp_path / "sub" / "a.txt"
    pio.atomic_write_text(path, "one\n")
    with pytest.raises(FileExistsError, match="a.txt exists"):
        pio.atomic_write_text(path, "two\n")
    assert path.read_text() == "one\n"
    pio.atomic_write_text(path, "two\n", force=True)
    assert path.read_text() == "two\n"
    assert sorted(p.name for p in path.parent.iterdir()) == ["a.txt"]
    with pytest.raises(IsADirectoryError, match="is a directory"):
        pio.check_new_files([tmp_path], force=True)


#: Inputs of the cases that have required parameters (a new such case adds its own here).
REQUIRED_INPUTS = {"rathole3d": ("--cohesion-Pa", "2000", "--rathole-half-angle-deg", "5")}


@pytest.mark.slow
@pytest.mark.parametrize("case", list(psarc.CASES))
def test_every_registered_case_runs_with_plots(case, tmp_path):
    # New cases appear in the CLI by registration alone. A case with a required input (no
    # default, e.g. the rat hole's cohesion) refuses --defaults naming it, and writes nothing.
    required = [p.name for p in psarc.CASES[case].PARAMS if p.default is None and not p.optional]
    rc, out, err = run("run", case, "--defaults", "--n-cells", "8", "--out", tmp_path)
    if required:
        assert rc == 2 and required[0] in err and "required" in err, err
        assert not any(tmp_path.iterdir())
        rc, out, err = run("run", case, "--defaults", "--n-cells", "8", "--out", tmp_path,
                           *REQUIRED_INPUTS[case])
    assert rc == 0, err
    for name in (f"{case}_wall.csv", f"{case}_field.csv", f"{case}_wall.png", f"{case}_field.png"):
        assert (tmp_path / name).stat().st_size > 0
    rc, _, err = run("compare", case, "--n-cells", "8", "--rows", "3",
                     *REQUIRED_INPUTS.get(case, ()))
    assert rc == 0, err
