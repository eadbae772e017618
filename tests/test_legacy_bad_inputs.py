"""Bad input: the port stops as the real program does (legacy_qb64/bad_inputs/).

Each ``bad_inputs/<name>.meta`` records a real run of the compiled program (tools/qb64_expected.py)
on ``bad_inputs/<name>.answers.txt`` given as its command-line argument: a truncated answers
file, an empty one, CRLF and CR-only line ends, letters in a number, out-of-range values, a grid
too large for memory, a missing answers file, an output folder that does not exist.
``<name>.console.txt`` is what it printed. The port
run the same way (``python -m psarc.legacy CASE ANSWERS``, here :func:`psarc.legacy.main`) must
give the same exit status and print the same bytes, within a second, and where the program wrote
an output, the same output.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import sys
import tracemalloc

import pytest

from psarc.legacy import main
from psarc.legacy._qbasic import BAS_DIR, sha256_of

BAD = BAS_DIR / "bad_inputs"
METAS = sorted(p.stem for p in BAD.glob("*.meta"))


def read_meta(path) -> dict:
    out = {}
    for line in path.read_text(encoding="ascii").splitlines():
        k, v = line.split("=", 1)
        out[k] = v
    return out


def test_bad_inputs_cover_the_cases_of_the_issue():
    metas = {n: read_meta(BAD / f"{n}.meta") for n in METAS}
    special = {"silo2d_missing_file", "silo2d_output_dir_missing"}
    assert {p.name[: -len(".answers.txt")] for p in BAD.glob("*.answers.txt")} | special == set(
        metas
    )
    rcs = {n: m["rc"] for n, m in metas.items()}
    assert rcs["silo2d_trunc3"] == rcs["silo2d_empty"] == rcs["silo2d_missing_file"] == "1"
    assert rcs["silo2d_output_dir_missing"] == "1"  # QB64 ERROR 64 (bad file name) from ERRTRAP
    assert rcs["silo2d_crlf"] == rcs["wedge2d_small_crlf"] == rcs["cone3d_small_cr_only"] == "0"
    assert rcs["silo2d_huge_arrays"] == rcs["rathole3d_huge_arrays"] == "2"
    for name in ("silo2d_trunc3", "silo2d_empty", "cone3d_trunc3", "rathole3d_trunc3"):
        # piped to the console instead, the same answers hang the real program (README.md)
        assert metas[name]["stdin_rc"].startswith("timeout"), name
    for n, m in metas.items():  # the real program stops within a second, with one line or none
        assert float(m["seconds"]) < 1.0, n
        assert (BAD / f"{n}.console.txt").read_bytes().count(b"\n") <= 1, n


#: rathole3d_huge_arrays marches the 120 arcs of its automatic grid in Python before its size
#: check, as the program does (about 16 s under tracemalloc): with ``-m slow``; silo2d_huge_arrays
#: keeps the refusal of a grid too large for memory in the default run.
PORT_STOPS = [pytest.param(n, marks=pytest.mark.slow) if n == "rathole3d_huge_arrays" else n
              for n in METAS]


@pytest.mark.parametrize("name", PORT_STOPS)
def test_port_stops_as_the_real_program(name, tmp_path, monkeypatch, capsys):
    meta = read_meta(BAD / f"{name}.meta")
    case = meta["bas"][: -len(".bas")]
    assert meta["bas_sha256"] == sha256_of(BAS_DIR / meta["bas"]), (
        f"bad_inputs/{name}.meta was made from another {meta['bas']}: regenerate with "
        "python tools/qb64_expected.py PATH/TO/qb64pe (legacy_qb64/README.md)"
    )
    src = BAS_DIR / meta["answers"]
    args = meta["args"].split()
    assert args[0] == meta["answers"]
    # the same relative names from the start folder, as the program was run
    (tmp_path / meta["answers"]).parent.mkdir(parents=True)
    if src.is_file():
        assert meta["answers_sha256"] == sha256_of(src)
        shutil.copy2(src, tmp_path / meta["answers"])
    monkeypatch.chdir(tmp_path)
    capsys.readouterr()
    refused = meta["rc"] != "0"
    if refused:
        tracemalloc.start()
    try:
        rc = main([case, *args])
        peak_bytes = tracemalloc.get_traced_memory()[1] if refused else 0
    finally:
        if refused:
            tracemalloc.stop()
    out = capsys.readouterr().out
    assert str(rc) == meta["rc"]
    assert out.encode("ascii") == (BAD / f"{name}.console.txt").read_bytes()
    # a refused input stops before the grid is allocated (the real program: before DIM, within
    # the second its .meta records); memory, not wall-clock time, so a loaded machine cannot fail it
    assert peak_bytes < 20e6, f"{peak_bytes / 1e6:.1f} MB"
    written = tmp_path / f"{case}.out"
    expected = meta["output_sha256"].split()[0]
    if expected == "none":
        assert not written.exists()
    else:
        assert hashlib.sha256(written.read_bytes()).hexdigest() == expected


@pytest.mark.slow  # subprocess
def test_module_entry_point_gives_the_exit_status(tmp_path):
    """``python -m psarc.legacy``: the status reaches the shell; the output goes to the folder
    it was started from (or the second argument)."""
    env = dict(os.environ, PYTHONPATH=str(BAS_DIR.parent))
    trunc = BAD / "silo2d_trunc3.answers.txt"
    proc = subprocess.run(
        [sys.executable, "-m", "psarc.legacy", "silo2d", str(trunc)],
        cwd=tmp_path,
        capture_output=True,
        env=env,
    )
    assert proc.returncode == 1
    assert proc.stdout == (BAD / "silo2d_trunc3.console.txt").read_bytes()
    good = BAS_DIR / "inputs" / "silo2d_small_active_cohesive.txt"
    proc = subprocess.run(
        [sys.executable, "-m", "psarc.legacy", "silo2d", str(good), "sub.out"],
        cwd=tmp_path,
        capture_output=True,
        env=env,
    )
    assert proc.returncode == 0 and proc.stdout == b""
    meta = (BAS_DIR / "expected" / "silo2d_small_active_cohesive.meta").read_text()
    digest = hashlib.sha256((tmp_path / "sub.out").read_bytes()).hexdigest()
    assert f"output_sha256={digest}" in meta
    proc = subprocess.run(
        [sys.executable, "-m", "psarc.legacy", "nosuchcase"],
        cwd=tmp_path,
        capture_output=True,
        env=env,
    )
    assert proc.returncode == 64 and b"usage" in proc.stderr


@pytest.mark.slow  # subprocess
def test_console_answers_at_an_early_end():
    """Piped to the console, the real program waits for ever at an early end (stdin_rc in the
    .meta); the port reports it as the answers file case, after printing the prompts."""
    env = dict(os.environ, PYTHONPATH=str(BAS_DIR.parent))
    proc = subprocess.run(
        [sys.executable, "-m", "psarc.legacy", "silo2d"],
        input=(BAD / "silo2d_trunc3.answers.txt").read_bytes(),
        capture_output=True,
        env=env,
        timeout=60,
    )
    assert proc.returncode == 1
    assert proc.stdout == (
        b"ANGLE OF INTERNAL FRICTION PHI (DEG)? WALL FRICTION ANGLE PHIW (DEG)? "
        b"BULK DENSITY RHO (KG/M3)? COHESION C (PA)? "
        + (BAD / "silo2d_trunc3.console.txt").read_bytes()
    )
