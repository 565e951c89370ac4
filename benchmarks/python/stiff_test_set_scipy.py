#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""SciPy's side of the stiff test-set benchmark (benchmarks/stiff_test_set.cpp).

The same four problems of the Bari "Test Set for IVP Solvers" (HIRES, OREGO, ROBER to 1e11,
VDPOL with eps = 1e-6), the same initial values, references (tests/support/stiff_systems.hpp
cites each), analytic Jacobians, tolerance grid rtol = 10^(-4 - k/4), k = 0..24 (or
--per-decade N: N points per decade) and the test set's atol, solved by solve_ivp's Radau, BDF
and LSODA. Per problem and method it prints, for 6 and 8 mixed-error significant correct digits
(mescd), the three measures the C++ program prints: the cheapest run reaching them, the
cheapest that keeps them (every tighter rtol of the grid reaches them too), and F at exactly
those digits from a line fitted through the runs within one digit. The error at a run's end
point can cancel by chance, which the first measure rewards and a fine grid finds.

    /usr/bin/python3 benchmarks/python/stiff_test_set_scipy.py [--per-decade 4] [--problem VDPOL]
    /usr/bin/python3 benchmarks/python/stiff_test_set_scipy.py --quick   # the ctest smoke run
"""

import argparse
import math

import numpy as np
from scipy.integrate import solve_ivp


def hires():
    def f(t, y):
        r = 280.0 * y[5] * y[7]
        return [-1.71 * y[0] + 0.43 * y[1] + 8.32 * y[2] + 0.0007, 1.71 * y[0] - 8.75 * y[1],
                -10.03 * y[2] + 0.43 * y[3] + 0.035 * y[4], 8.32 * y[1] + 1.71 * y[2] - 1.12 * y[3],
                -1.745 * y[4] + 0.43 * y[5] + 0.43 * y[6],
                -r + 0.69 * y[3] + 1.71 * y[4] - 0.43 * y[5] + 0.69 * y[6], r - 1.81 * y[6],
                -(r - 1.81 * y[6])]

    def jac(t, y):
        j = np.zeros((8, 8))
        j[0, :3] = [-1.71, 0.43, 8.32]
        j[1, :2] = [1.71, -8.75]
        j[2, 2:5] = [-10.03, 0.43, 0.035]
        j[3, 1:4] = [8.32, 1.71, -1.12]
        j[4, 4:7] = [-1.745, 0.43, 0.43]
        j[5, 3:8] = [0.69, 1.71, -0.43 - 280.0 * y[7], 0.69, -280.0 * y[5]]
        j[6, 5:8] = [280.0 * y[7], -1.81, 280.0 * y[5]]
        j[7] = -j[6]
        return j

    y0 = np.zeros(8)
    y0[0], y0[7] = 1.0, 0.0057
    ref = [0.7371312573325668e-3, 0.1442485726316185e-3, 0.5888729740967575e-4,
           0.1175651343283149e-2, 0.2386356198831331e-2, 0.6238968252742796e-2,
           0.2849998395185769e-2, 0.2850001604814231e-2]
    return f, jac, y0, 321.8122, 1e-4, ref


def orego():
    def f(t, y):
        return [77.27 * (y[1] + y[0] * (1.0 - 8.375e-6 * y[0] - y[1])),
                (y[2] - (1.0 + y[0]) * y[1]) / 77.27, 0.161 * (y[0] - y[2])]

    def jac(t, y):
        return [[77.27 * (1.0 - 2.0 * 8.375e-6 * y[0] - y[1]), 77.27 * (1.0 - y[0]), 0.0],
                [-y[1] / 77.27, -(1.0 + y[0]) / 77.27, 1.0 / 77.27], [0.161, 0.0, -0.161]]

    ref = [0.1000814870318523e+01, 0.1228178521549917e+04, 0.1320554942846706e+03]
    return f, jac, [1.0, 2.0, 3.0], 360.0, 1.0, ref


def rober():
    def f(t, y):
        return [-0.04 * y[0] + 1e4 * y[1] * y[2],
                0.04 * y[0] - 1e4 * y[1] * y[2] - 3e7 * y[1] * y[1], 3e7 * y[1] * y[1]]

    def jac(t, y):
        return [[-0.04, 1e4 * y[2], 1e4 * y[1]],
                [0.04, -1e4 * y[2] - 6e7 * y[1], -1e4 * y[1]], [0.0, 6e7 * y[1], 0.0]]

    ref = [0.2083340149701255e-07, 0.8333360770334713e-13, 0.9999999791665050]
    return f, jac, [1.0, 0.0, 0.0], 1e11, 1e-4, ref


def vdpol():
    eps = 1e-6

    def f(t, y):
        return [y[1], ((1.0 - y[0] * y[0]) * y[1] - y[0]) / eps]

    def jac(t, y):
        return [[0.0, 1.0], [(-2.0 * y[0] * y[1] - 1.0) / eps, (1.0 - y[0] * y[0]) / eps]]

    ref = [0.1706167732170483e+01, -0.8928097010247975e+00]
    return f, jac, [2.0, 0.0], 2.0, 1.0, ref


PROBLEMS = {"HIRES": hires, "OREGO": orego, "ROBER": rober, "VDPOL": vdpol}
METHODS = ("Radau", "BDF", "LSODA")


def mescd(y, ref, rtol, atol):
    ref = np.asarray(ref)
    return -math.log10(np.max(np.abs(y - ref) / (atol / rtol + np.abs(ref))))


def cheapest(runs, digits, keep):
    """Fewest F among runs reaching `digits`; with `keep`, only runs after which every tighter
    rtol reaches them too (runs are in order of decreasing rtol)."""
    best = None
    for i, run in enumerate(runs):
        reached = run["ok"] and run["mescd"] >= digits
        if keep:
            reached = reached and all(r["ok"] and r["mescd"] >= digits for r in runs[i:])
        if reached and (best is None or run["nfev"] < best["nfev"]):
            best = run
    return best


def fitted(runs, digits):
    """F at exactly `digits`, from the least-squares line of log10(F) against mescd through the
    runs within one digit of the level (at least 3, on both sides of it); None when there are
    not. A line through the neighbours is not moved much by one run's lucky cancellation."""
    near = [r for r in runs if r["ok"] and abs(r["mescd"] - digits) <= 1]
    if len(near) < 3 or min(r["mescd"] for r in near) >= digits or \
            max(r["mescd"] for r in near) <= digits:
        return None
    slope, intercept = np.polyfit([r["mescd"] for r in near],
                                  [math.log10(r["nfev"]) for r in near], 1)
    return 10.0 ** (intercept + slope * digits)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--per-decade", type=int, default=4)
    parser.add_argument("--problem", choices=sorted(PROBLEMS), action="append")
    parser.add_argument("--quick", action="store_true", help="rtol 1e-4 and 1e-6 only")
    args = parser.parse_args()
    rtols = [10.0 ** (-4.0 - k / args.per_decade) for k in range(6 * args.per_decade + 1)]
    if args.quick:
        rtols = [1e-4, 1e-6]
    print("| problem | method | 6 digits: F (rtol) | kept: F (rtol) | fitted F "
          "| 8 digits: F (rtol) | kept: F (rtol) | fitted F |")
    print("|---|---|---|---|---|---|---|---|")
    for name in args.problem or list(PROBLEMS):
        f, jac, y0, t_end, atol_per_rtol, ref = PROBLEMS[name]()
        for method in METHODS:
            runs = []
            for rtol in rtols:
                atol = rtol * atol_per_rtol
                sol = solve_ivp(f, (0.0, t_end), y0, method=method, rtol=rtol, atol=atol, jac=jac)
                runs.append({"rtol": rtol, "ok": sol.success, "nfev": sol.nfev,
                             "mescd": mescd(sol.y[:, -1], ref, rtol, atol)})
            cells = []
            for digits in (6.0, 8.0):
                for keep in (False, True):
                    run = cheapest(runs, digits, keep)
                    cells.append("not reached" if run is None else
                                 f"{run['nfev']} ({run['rtol']:.3g})")
                fit = fitted(runs, digits)
                cells.append("-" if fit is None else f"{fit:.0f}")
            print(f"| {name} | {method} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
