"""Piecewise polynomials of the autonomous flows (psarc.solvers.piecewise, docs/theory-insert.md
I-11): a Branch reproduces its function, finds each point's piece in its table of equal cells as
a binary search in its edges does, and the flow's inverse and quadrature do not depend on how
many panels are evaluated at once."""
import numpy as np

from psarc.solvers import lineflow, piecewise


def test_a_branch_finds_the_pieces_of_a_binary_search_and_reproduces_its_function():
    # exp(-x) / (1.05 - sin x): halved most where it varies fastest, its pieces from equal ones
    def f(x):
        return np.exp(-x) / (1.05 - np.sin(x))
    br = piecewise.piecewise(f, 0.0, 3.0, 4, 1e-14)
    assert br.cells is not None and br.coef.shape[0] > 4
    v = np.r_[np.linspace(0.0, 3.0, 20001), br.edges]
    got = br.eta(v)
    np.testing.assert_allclose(got, f(v), rtol=1e-13)
    cells, br.cells = br.cells, None     # the binary search in the edges
    np.testing.assert_allclose(br.eta(v), got, rtol=2e-16, atol=0)
    br.cells = cells
    # pieces not halved from equal ones: the binary search
    odd = piecewise.Branch(br.coef[:3], np.array([0.0, 0.1, 0.5 ** 0.5, 1.0]))
    assert odd.cells is None


def test_the_panels_in_blocks_give_the_flow_of_one_block(monkeypatch):
    # d eta / du = 0.5 - eta, p = 1 + eta, q = 3: the quadrature's rows cut into blocks of 3
    line = ((0.1, 0.5), (-0.5, 1.0), (0.0, 0.5, 0.0, 0.0, 1.0, 1.0, 1.0))

    def rates(zc, R, eta, c, sin=np.sin, cos=np.cos):
        eta = np.asarray(eta)
        return (0.5 - eta) / R, (1.0 + eta) / R, 3.0 / R + 0.0 * eta
    fl = lineflow.flow(line, rates, 1.0, lambda: None)
    eta0 = np.linspace(0.0, 1.0, 11)
    x0 = np.full(11, 0.3)
    x1 = x0 * np.exp(np.linspace(0.1, 6.0, 11))
    args = (fl, x0, eta0, np.zeros(11), np.ones(11), 1e-10, 1.0, lambda: None, x1)
    one = lineflow.trace(*args)
    monkeypatch.setattr(lineflow, "BLOCK", 3)
    blocks = lineflow.trace(*args)
    assert one[3].all() and blocks[3].all()
    for a, b in zip(one[:3], blocks[:3], strict=True):
        np.testing.assert_allclose(b, a, rtol=1e-14, atol=1e-15)   # (round-off)
