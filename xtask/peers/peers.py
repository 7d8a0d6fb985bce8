"""The peers' side of `cargo xtask bench-compare` (docs/performance.md).

Reads the inputs the sculpt side wrote (`DIR/inputs`: the same 50×50 map
and goals, the same 1000×1000 map and goal, the same random graph and Q
table), builds the same systems and sweep, and times them, writing
`DIR/peers.json`: for each workload the median, quartiles and count of
repeated runs, in seconds, and what was checked.

- H1: scipy.sparse.linalg.splu (SuperLU, COLAMD ordering) of the 5-point
  matrix sculpt factors (free cell: 4 on the diagonal, -1 to each free
  orthogonal neighbour; obstacle cell: a decoupled 1), then 10 solves with
  e_g, each field divided by its value at its goal.
- H2: pyamg's Ruge-Stuben solver on the 1000×1000 free map's matrix: setup
  and one solve of A x = e_g to a relative residual of 1e-10 (pyamg's
  default stopping rule), then x / x[g]. Its componentwise error against
  sculpt's direct field is reported, so that speed is not bought silently
  with accuracy.
- Q1: one synchronous sweep, vectorised: Q' = p w[t] + (1 - p) gamma Q,
  V = max over each state's 4 actions, w' = r_into + gamma V.

Run: python peers.py DIR [--repeat N]
"""

import argparse
import json
import pathlib
import statistics
import sys
import time

import numpy as np
import scipy
import scipy.sparse as sp
import scipy.sparse.linalg as spla
import pyamg


def timed(f, repeat, min_time=0.0):
    """Runs f repeat times (more while the total is under min_time)."""
    times = []
    out = None
    start = time.perf_counter()
    while len(times) < repeat or time.perf_counter() - start < min_time:
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
        if len(times) >= 10_000:
            break
    q = statistics.quantiles(times, n=4) if len(times) > 1 else [times[0]] * 3
    return out, {"median_s": statistics.median(times), "q1_s": q[0], "q3_s": q[2], "runs": len(times)}


def laplacian(free):
    """sculpt's 5-point matrix of a grid (True = free), cells row-major."""
    rows, cols = free.shape
    n = rows * cols
    idx = np.arange(n).reshape(rows, cols)
    diag = np.where(free.ravel(), 4.0, 1.0)
    r, c, v = [np.arange(n)], [np.arange(n)], [diag]
    for a, b in ((idx[:, :-1], idx[:, 1:]), (idx[:-1, :], idx[1:, :])):
        a, b = a.ravel(), b.ravel()
        both = free.ravel()[a] & free.ravel()[b]
        a, b = a[both], b[both]
        r += [a, b]
        c += [b, a]
        v += [-np.ones(len(a)), -np.ones(len(a))]
    return sp.csc_matrix((np.concatenate(v), (np.concatenate(r), np.concatenate(c))), shape=(n, n))


def h1(inputs, side, repeat):
    text = (inputs / "h1-map.txt").read_text().split()
    free = np.array([[ch != "#" for ch in line] for line in text])
    cols = free.shape[1]
    goals = [r * cols + c for r, c in side["H1"]["goals"]]
    a = laplacian(free)
    n = a.shape[0]

    def run():
        lu = spla.splu(a, permc_spec="COLAMD")
        b = np.zeros((n, len(goals)))
        b[goals, np.arange(len(goals))] = 1.0
        x = lu.solve(b)
        return x / x[goals, np.arange(len(goals))]

    psi, t = timed(run, repeat, min_time=2.0)
    assert np.allclose(psi[goals, np.arange(len(goals))], 1.0)
    r = a @ psi
    r[goals, np.arange(len(goals))] = 0.0  # A psi vanishes off each field's goal
    t["check"] = f"10 fields, psi = 1 at each goal, max |A psi| off the goals {np.abs(r).max():.1g}"
    return t


def h2(inputs, side, repeat):
    rows, cols = side["H2"]["rows"], side["H2"]["cols"]
    g = side["H2"]["goal"][0] * cols + side["H2"]["goal"][1]
    a = laplacian(np.ones((rows, cols), dtype=bool)).tocsr()
    b = np.zeros(a.shape[0])
    b[g] = 1.0

    def run():
        ml = pyamg.ruge_stuben_solver(a)
        x = ml.solve(b, tol=1e-10)
        return x / x[g]

    psi, t = timed(run, repeat)
    exact = np.load(inputs / "h2-psi.npy")
    rel = np.abs(psi - exact) / exact
    t["componentwise_error"] = float(rel.max())
    t["error_at_99_percent"] = float(np.quantile(rel, 0.99))
    t["check"] = (f"max componentwise error against sculpt's direct field {rel.max():.2g} "
                  f"(99 % of cells within {np.quantile(rel, 0.99):.2g}); smallest psi {exact.min():.2g}")
    return t


def q1(inputs, side, repeat):
    offsets = np.load(inputs / "q1-offsets.npy")
    targets = np.load(inputs / "q1-targets.npy").astype(np.intp)
    p = np.load(inputs / "q1-p.npy")
    q = np.load(inputs / "q1-q.npy")
    n = len(offsets) - 1
    degree = len(targets) // n
    assert np.all(np.diff(offsets) == degree), "Q1's graph has a constant degree"
    gamma = side["Q1"]["gamma"]
    goal = side["Q1"]["goal"]
    into = np.zeros(n)
    into[goal] = 1.0
    v = q.reshape(n, degree).max(axis=1)
    v[goal] = 0.0
    w = into + gamma * v
    one_minus_p_gamma = (1.0 - p) * gamma  # fixed between sweeps, as sculpt's P is

    def run():
        q_new = p * w[targets] + one_minus_p_gamma * q
        dq = np.abs(q_new - q).max()
        best = q_new.reshape(n, degree).max(axis=1)
        best[goal] = 0.0
        w_new = into + gamma * best
        return q_new, w_new, dq

    _, t = timed(run, repeat, min_time=3.0)
    t["check"] = f"{n} states x {degree} actions, one sweep from sculpt's Q after 3 sweeps"
    return t


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir", type=pathlib.Path)
    ap.add_argument("--repeat", type=int, default=10)
    ap.add_argument("--only", nargs="*", default=["H1", "H2", "Q1"])
    args = ap.parse_args()
    inputs = args.dir / "inputs"
    side = json.loads((args.dir / "sculpt-side.json").read_text())
    out = {"versions": {"python": sys.version.split()[0], "numpy": np.__version__,
                        "scipy": scipy.__version__, "pyamg": pyamg.__version__}}
    for name, f in (("H1", h1), ("H2", h2), ("Q1", q1)):
        if name in args.only and name in side:
            out[name] = f(inputs, side, args.repeat)
            print(f"{name}: median {out[name]['median_s'] * 1e3:.3f} ms over {out[name]['runs']} runs",
                  file=sys.stderr)
    (args.dir / "peers.json").write_text(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
