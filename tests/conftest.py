"""Shared test configuration: the ``slow`` marker and which tests carry it.

``python -m pytest`` runs the fast suite (``-m "not slow"`` in pyproject.toml), which has at
least one test of every case and every implementation;
``python -m pytest -m "slow or not slow"`` (the README's test command, run by ``.ci/run``)
runs everything. Slow are:

* the exhaustive and extreme-input studies (tests/test_numerics_extremes.py);
* every test of a LibreOffice recalculation (tests/test_spreadsheets_recalc.py and any test
  using its ``recalculated`` fixture);
* every test that starts a Python subprocess (``python -m psarc``, ``python -m psarc.legacy``,
  a tool or a fresh interpreter), marked where it is written or by :data:`SLOW_NODES` below;
* the checks that a generated docs section is current (each regenerates it, on fine grids);
* the costly members of a parametrised set whose representative members stay in the fast
  suite (the full-size legacy examples beside every program's small-grid case, the committed
  workbooks beside one centred and one annular layout), marked where they are written.
"""
from __future__ import annotations

import pytest

#: Test modules that are slow as a whole (file name, reason).
SLOW_MODULES = {
    "test_numerics_extremes.py": "extreme inputs at the edge of double precision",
    "test_spreadsheets_recalc.py": "LibreOffice recalculation",
}
#: Individual slow tests of modules maintained elsewhere (test name prefix, reason).
SLOW_NODES = {
    "test_cli_diff_legacy.py::test_real_qb64_outputs_match_the_port": "subprocess",
    "test_sweep.py::test_an_interrupted_sweep_leaves_a_valid_partial_file": "subprocess",
    "test_rathole_criterion.py::test_generated_docs_section_is_up_to_date":
        "regenerates docs/rathole.md's tables",
}
#: Fixtures that make a test slow.
SLOW_FIXTURES = {"recalculated": "LibreOffice recalculation"}


def pytest_collection_modifyitems(config, items):
    for item in items:
        name = item.path.name
        node = f"{name}::{item.name}"
        slow = (name in SLOW_MODULES
                or any(node.startswith(prefix) for prefix in SLOW_NODES)
                or any(f in SLOW_FIXTURES for f in getattr(item, "fixturenames", ())))
        if slow:
            item.add_marker(pytest.mark.slow)


@pytest.fixture(scope="session")
def recalculated(tmp_path_factory):
    """The LibreOffice-recalculated workbooks, once per session
    (:func:`spreadsheets_fixtures.recalculated_set`; skips without LibreOffice, fails under
    ``CI=true``)."""
    from spreadsheets_fixtures import recalculated_set

    return recalculated_set(tmp_path_factory.mktemp("recalc"))
