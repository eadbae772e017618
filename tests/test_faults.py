"""Faults and size limits: output sets written whole or not at all under a full disk,
a failing writer, an interruption, a read-only folder and a killed command line; grids above
the caps refused before anything is allocated; the stability advice always accepted; the
largest accepted grid within its memory budget."""
import errno
import importlib.util
import os
import re
import signal
import subprocess
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np
import pytest

import psarc
from psarc import grid
from psarc.output import files as pio

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("robustness_report",
                                               ROOT / "tools" / "robustness_report.py")
report = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(report)


def outputs(folder, n=5, fail_at=None, exc=None):
    def make(i):
        def f():
            if i == fail_at:
                raise exc
            return f"# file {i}\n" + "1.0,2.0\n" * 2000
        return f
    return [(folder / f"t{i}.csv", make(i)) for i in range(n)]


def leftovers(folder: Path):
    """Everything in the target folder and every hidden entry beside it."""
    inside = sorted(p.name for p in folder.iterdir()) if folder.exists() else []
    beside = sorted(p.name for p in folder.parent.iterdir() if p.name.startswith("."))
    return inside, beside


@pytest.mark.parametrize("existing", [False, True])
@pytest.mark.parametrize("fail_at", [0, 2, 4])
def test_full_disk_leaves_no_file_and_names_the_file(tmp_path, fail_at, existing):
    out = tmp_path / "out"
    if existing:
        out.mkdir()
    files = outputs(out, fail_at=fail_at, exc=OSError(errno.ENOSPC, "No space left on device"))
    with pytest.raises(OSError, match=rf"could not write {re.escape(str(out))}/t{fail_at}.csv "
                                      r"\(No space left on device\); no file of the set"):
        pio.write_set(files)
    assert leftovers(out) == ([], [])


def test_full_disk_at_the_write_itself(tmp_path, monkeypatch):
    # the file system fills while the third file is flushed: a failing os.fsync
    calls = []

    def fsync(fd):
        calls.append(fd)
        if len(calls) == 3:
            raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(pio.os, "fsync", fsync)
    out = tmp_path / "out"
    with pytest.raises(OSError, match=r"t2.csv \(No space left on device\)"):
        pio.write_set(outputs(out))
    assert leftovers(out) == ([], [])


@pytest.mark.parametrize("exc", [KeyboardInterrupt(), RuntimeError("the figure failed")])
def test_interrupted_or_failing_writer_leaves_nothing(tmp_path, exc):
    out = tmp_path / "out"
    with pytest.raises(type(exc)):
        pio.write_set(outputs(out, fail_at=3, exc=exc))
    assert leftovers(out) == ([], [])


def test_interrupted_move_into_an_existing_folder_is_undone(tmp_path, monkeypatch):
    out = tmp_path / "out"
    out.mkdir()
    (out / "keep.txt").write_text("mine")
    real = os.replace
    moves = []

    def replace(a, b):
        moves.append(b)
        if len(moves) == 3:
            raise KeyboardInterrupt
        real(a, b)

    monkeypatch.setattr(pio.os, "replace", replace)
    with pytest.raises(KeyboardInterrupt):
        pio.write_set(outputs(out))
    assert leftovers(out) == (["keep.txt"], [])


def test_read_only_folder(tmp_path, monkeypatch):
    # root ignores permission bits, so the refusal of the file system is simulated
    out = tmp_path / "out"
    out.mkdir()

    def mkdtemp(**kw):
        raise PermissionError(errno.EACCES, "Permission denied", str(out))

    monkeypatch.setattr(pio.tempfile, "mkdtemp", mkdtemp)
    with pytest.raises(PermissionError, match="Permission denied"):
        pio.write_set(outputs(out))
    assert leftovers(out) == ([], [])


def test_a_whole_set_moves_into_place_and_refuses_to_overwrite(tmp_path):
    out = tmp_path / "new" / "out"
    written = pio.write_set(outputs(out, n=3))
    assert [p.name for p in written] == ["t0.csv", "t1.csv", "t2.csv"]
    assert leftovers(out) == (["t0.csv", "t1.csv", "t2.csv"], [])
    with pytest.raises(FileExistsError, match="t0.csv exists"):
        pio.write_set(outputs(out, n=3))
    pio.write_set(outputs(out, n=3), force=True)
    assert leftovers(out) == (["t0.csv", "t1.csv", "t2.csv"], [])


def test_result_files_are_written_as_a_set(tmp_path):
    from psarc.output.results import result_files, write_files

    res = psarc.solve("silo2d", n_cells=4)
    files = result_files(res, tmp_path / "run", "run", {}, plots=False)
    write_files(files, force=False)
    assert leftovers(tmp_path / "run")[0] == sorted(p.name for p, _ in files)


@pytest.mark.slow   # subprocess
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_killed_run_leaves_no_partial_set_and_no_hidden_file(tmp_path, sig):
    out = tmp_path / "out"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    proc = subprocess.Popen([sys.executable, "-m", "psarc", "run", "silo3d", "--defaults",
                             "--n-cells", "400", "--out", str(out)], cwd=tmp_path, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            # SIGINT as at a terminal, even from a suite run in the background
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:     # until the temporary folder has its first file
        staging = [p for p in tmp_path.iterdir() if p.name.endswith(".partial")]
        if staging and any(staging[0].iterdir()):
            break
        assert proc.poll() is None, "the run ended before it was killed"
        time.sleep(0.002)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert b"interrupted" in err
    assert not out.exists()
    assert [p.name for p in tmp_path.iterdir()] == []


# ---- size limits ---------------------------------------------------------------------------------
@pytest.mark.parametrize("case,kw", report.OVERSIZE, ids=[c for c, _ in report.OVERSIZE])
def test_size_caps_refuse_before_allocating(case, kw):
    tracemalloc.start()
    t0 = time.perf_counter()
    try:
        with pytest.raises(ValueError, match=r"above the limit of 1000000 steps and 10000000 "
                                             r"cells: use"):
            psarc.solve(case, **kw)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 50e6 and time.perf_counter() - t0 < 10.0


def test_vessel_cap_is_on_the_total():
    kw = dict(n_cells=3000, n_arcs_silo=2000, n_arcs_hopper=2000)  # 6e6 cells per section
    with pytest.raises(ValueError, match=r"the vessel's grid \(silo and hopper together\) has "
                                         r"n_arcs=4000 steps x n_cells=3000 = 12000000 cells"):
        psarc.build_scene("silo_cone3d", **kw)


def test_accurate_cost_checked():
    with pytest.raises(ValueError, match=r"silo2d \(accurate\) needs \d+ Chebyshev values"):
        psarc.solve("silo2d", method="accurate", n_cells=4, n_arcs=200_000, n_modes=200)


def advice_round_trip(case, draw, option, n_bad):
    """``(suggested, accepted)`` for a given grid of ``n_bad`` steps; None if it is stable."""
    try:
        psarc.solve(case, **{**draw, option: n_bad})
        return None
    except ValueError as exc:
        m = re.search(rf"use {option}(?: >= |=)(\d+)", str(exc))
        assert m, str(exc)
    n = int(m.group(1))
    psarc.solve(case, **{**draw, option: n})       # raises if the advice is refused
    return n


def test_stability_advice_is_always_accepted():
    rng = np.random.default_rng(17)
    checked = 0
    cases = ["silo2d", "silo3d", "wedge2d", "cone3d", "silo_wedge2d", "silo_cone3d",
             "insert3d", "rathole3d"]
    for i in range(48):
        case = cases[i % len(cases)]
        draw = report.bounded_draw(rng, case)
        try:
            psarc.solve(case, **draw)
        except ValueError:
            continue
        names = {p.name for p in psarc.cases.CASES[case].PARAMS}
        option = "n_arcs" if "n_arcs" in names else ("n_arcs_silo", "n_arcs_hopper")[i % 2]
        if advice_round_trip(case, draw, option, 3) is not None:
            checked += 1
    assert checked >= 15


def test_silo_advice_with_small_courant_per_metre():
    # c < 1 per metre of a wide silo: the advice used to be "n_arcs >= 1"
    n = advice_round_trip("silo2d", dict(half_width_m=40.0, height_m=50.0), "n_arcs", 1)
    assert n > 1


@pytest.mark.slow   # a subprocess solving 10^7 cells (about 15 s)
def test_largest_accepted_grid_fits():
    code = ("import resource, psarc\n"
            "r = psarc.solve('silo2d', half_width_m=100.0, height_m=10.0, n_cells=5000,"
            " n_arcs=2000)\n"
            "n = len(r.field)\n"
            "print(n, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=dict(os.environ, PYTHONPATH=str(ROOT)), timeout=600, check=True)
    n, peak_kb = map(int, out.stdout.split())
    assert n == 5000 * 2001 and n // 2001 * 2000 == grid.MAX_GRID_CELLS
    assert peak_kb * 1024 < grid.MEMORY_BUDGET_GB * 1e9 < 24e9


# ---- the generated page ------------------------------------------------------------------------
def counts(text):
    rows = re.findall(r"^\| ([a-z ]+) \| (\d+) \| (\d+) \|$", text, flags=re.M)
    return [(c, int(t), int(p)) for c, t, p in rows]


def test_robustness_page_is_current():
    text = (ROOT / "docs" / "robustness.md").read_text()
    assert text.startswith("# Robustness") and "Generated by `python tools/robustness_report.py`"\
        in text
    assert report.limits_text() in text          # the library's current limits
    rows = counts(text)
    assert [c for c, _, _ in rows] == list(report.CATEGORIES)
    assert all(t == p and t > 0 for _, t, p in rows), rows
    assert "peaked at" in text                   # the full run's measurement of the largest job


@pytest.mark.slow   # about half a minute
def test_robustness_quick_mode_reproduces_the_structure():
    rows = report.table("quick")
    assert [c for c, _, _ in rows] == list(report.CATEGORIES)
    assert all(t == p and t > 0 for _, t, p in rows), rows
    assert counts(report.counts_text(rows)) == rows


def test_a_sweep_range_too_long_is_refused_before_its_values_are_made():
    from psarc import cli

    rc = cli.main(["sweep", "silo2d", "--param", "phi_deg=20:40:100000000"])
    assert rc == 2


def test_a_workbook_beyond_the_export_budget_is_refused_before_any_sheet(tmp_path, monkeypatch):
    from psarc.spreadsheets import workbooks

    res = psarc.solve("silo2d", n_cells=10)
    cells = len(res.wall) * (8 * 10 + 40)
    monkeypatch.setattr(workbooks, "MAX_EXPORT_CELLS", cells - 1)
    with pytest.raises(ValueError, match=r"--xlsx: a workbook of this grid needs .* cells"):
        workbooks.to_workbook(res, tmp_path / "w.xlsx")
    assert not (tmp_path / "w.xlsx").exists()
    monkeypatch.setattr(workbooks, "MAX_EXPORT_CELLS", cells)
    assert workbooks.to_workbook(res, tmp_path / "w.xlsx").stat().st_size > 0
