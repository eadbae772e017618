"""The field of the method of characteristics (psarc.solvers.characteristics, docs/theory-insert.md
I-11) in an insert's pencil: next to the insert apex the stress is nearly a function of
eta / (t_a - t), a layer on the insert surface that narrows towards the apex, which a graded map
(Chebyshev points in asinh((t_a - t) / (w L)), Gauss points in a sinh-stretched eta) resolves
with fewer traced characteristics than the plain tensor grid; its interpolant agrees with
characteristics traced directly."""
import numpy as np
import pytest

import psarc
from psarc.solvers import characteristics as C
from psarc.solvers import tracing

STEEP = dict(phi_deg=55.0, phi_w_deg=25.0)   # the speed nearly vanishes inside the arcs
ETA = np.linspace(0.0005, 0.9995, 200)       # a fine grid across the arcs


def _pencil(sc):
    return [p for p in sc.family.pieces if p.kind == "pencil"][0]


def _traced(sc, t, eta):
    """The stress traced directly at the points (the reference)."""
    tr = C.Tracer(sc)
    C.regions(tr, None)
    tr.cone = C.ConeTop(sc)
    return tr.stress(t, eta, None, from_top=np.ones(t.size, bool))


def _pencil_error(sc, ref, **kw):
    """Largest field error on the pencil's arcs of the scene (fine eta grid), relative to the
    largest wall stress, and the number of characteristics the solve traced."""
    counts = []
    stress = tracing.Tracer.stress

    def spy(self, t, *a, **k):
        counts.append(np.size(t))
        return stress(self, t, *a, **k)
    tracing.Tracer.stress = spy
    try:
        s = C.solve_characteristics(sc, eta_out=ETA, **kw)
    finally:
        tracing.Tracer.stress = stress
    rows, values = ref
    return np.max(np.abs(s["sigma"][rows] - values)) / np.max(s["wall"]), sum(counts)


@pytest.fixture(scope="module", params=[{}, STEEP], ids=["default", "steep"])
def pencil_scene(request):
    sc = psarc.build_scene("insert3d", **request.param)
    p = _pencil(sc)
    t = np.asarray(sc.r, dtype=float)
    rows = np.nonzero((t >= p.t_lo) & (t < p.t_hi))[0]
    T, E = np.repeat(t[rows], ETA.size), np.tile(ETA, rows.size)
    return sc, (rows, _traced(sc, T, E).reshape(rows.size, ETA.size))


def test_graded_field_beats_the_plain_grid_with_fewer_characteristics(pencil_scene, monkeypatch):
    # Against characteristics traced directly on the pencil's arcs: the default graded grid
    # (22 x 32 points) errs less than the plain 32 x 32 grid (measured 1.1e-5 against 1.4e-5,
    # steep insert 2.3e-5 against 6.4e-5) and the solve traces 308 characteristics fewer.
    sc, ref = pencil_scene
    graded, n_graded = _pencil_error(sc, ref)
    monkeypatch.setattr(C, "APEX_GRADE", None)
    plain, n_plain = _pencil_error(sc, ref)
    assert graded < plain
    assert n_graded <= n_plain - (32 * 32 - np.prod(C.APEX_FIELD_NODES)) + 20


def test_graded_field_converges_geometrically(pencil_scene, monkeypatch):
    # The map makes the stress near the apex smooth in the grid's variables: doubling the
    # points from 16 x 24 to 32 x 44 divides the error by more than 10 (measured 22, steep
    # insert 28), where the plain grid, resolving the layer algebraically, gains 8 (steep 11).
    sc, ref = pencil_scene
    coarse, _ = _pencil_error(sc, ref, n_field=(16, 24))
    fine, _ = _pencil_error(sc, ref, n_field=(32, 44))
    assert fine < coarse / 10
    monkeypatch.setattr(C, "APEX_GRADE", None)
    plain_coarse, _ = _pencil_error(sc, ref, n_field=(16, 24))
    assert coarse < plain_coarse   # at the same points, the graded grid is the better one


def _pencil_entry(sc):
    tr = C.Tracer(sc)
    regs = C.regions(tr, None)
    tr.cone = C.ConeTop(sc)
    reg = [r for r in regs if sc.family.pieces[r.j].kind == "pencil"][0]
    counts = C.APEX_FIELD_NODES if reg.graded else C.FIELD_NODES
    return reg, C._trace_regions(tr, [reg], 40, 60, counts, None)[0]


def test_field_values_on_the_map_agree_with_direct_tracing(monkeypatch):
    # The pencil's interpolant on its graded map: at its own nodes the traced values (the nodes
    # and the interpolant share one map, Region.field_map and its inverse); at random points
    # between them, labels and positions of any arc (down to eta = 1e-4), close to the
    # characteristics traced there: within 3e-4 of the largest wall stress (measured 2.1e-4,
    # within 1% of the pencil's length below the apex, where the layer is thinnest; the plain
    # 32 x 32 grid 3.4e-4) and, below that, within half the plain grid's error (measured 6.1e-5
    # against 2.6e-4).
    sc = psarc.build_scene("insert3d")
    reg, entry = _pencil_entry(sc)
    assert reg.graded
    x, _, xi, _, vals = entry["field"]
    nt, ne = x.size, xi.size
    assert (nt, ne) == C.APEX_FIELD_NODES
    T = np.repeat(reg.label(x, field=True), ne)
    E = reg.field_map(T, np.tile(xi, nt))
    scaled = (E - reg.eta_lo(T)) / (reg.eta_hi(T) - reg.eta_lo(T))
    np.testing.assert_allclose(reg.field_map(T, scaled, inverse=True), np.tile(xi, nt),
                               rtol=0, atol=1e-13)
    np.testing.assert_allclose(C.field_values([entry], T, E), vals, rtol=1e-12)
    rng = np.random.default_rng(7)
    t = rng.uniform(reg.lo, reg.hi, 600)
    eta = 10.0 ** rng.uniform(-4, 0, 600)
    ref = _traced(sc, t, eta)
    scale = np.max(np.abs(entry["wall2"][2]))
    err = np.abs(C.field_values([entry], t, eta) - ref) / scale
    monkeypatch.setattr(C, "APEX_GRADE", None)
    _, plain = _pencil_entry(sc)
    err_plain = np.abs(C.field_values([plain], t, eta) - ref) / scale
    below = t < reg.hi - 0.01 * (reg.hi - reg.lo)
    assert err.max() < 3e-4 and err.max() < err_plain.max()
    assert err[below].max() < 0.5 * err_plain[below].max()
