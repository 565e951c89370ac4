#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Checks that an example's CSV output is complete and physically sane.

Usage: check_output.py <example-name> <output-directory>
Standard library only, so it runs wherever ctest runs the examples.
"""
import csv
import math
import sys
from collections import defaultdict
from pathlib import Path


def fail(message):
    print(f"FAILED: {message}")
    sys.exit(1)


def read_csv(directory, name, columns):
    path = Path(directory) / name
    if not path.is_file():
        fail(f"{path} was not written")
    with path.open(newline="") as handle:
        reader = csv.DictReader(handle)
        if reader.fieldnames != columns:
            fail(f"{path}: header {reader.fieldnames}, expected {columns}")
        rows = list(reader)
    if not rows:
        fail(f"{path} has a header but no rows")
    for number, row in enumerate(rows, start=2):
        if None in row or any(value is None or value == "" for value in row.values()):
            fail(f"{path}:{number}: incomplete row {row}")
    return rows


def numbers(rows, column):
    values = [float(row[column]) for row in rows]
    if not all(math.isfinite(v) for v in values):
        fail(f"column {column} has non-finite values")
    return values


def by_trajectory(rows):
    groups = defaultdict(list)
    for row in rows:
        groups[row["trajectory"]].append(row)
    return groups


def check_pendulum_phase_portrait(directory):
    columns = ["trajectory", "kind", "t", "theta", "omega", "energy"]
    frictionless = read_csv(directory, "pendulum_frictionless.csv", columns)
    damped = read_csv(directory, "pendulum_damped.csv", columns)
    for rows in (frictionless, damped):
        for column in ("t", "theta", "omega", "energy"):
            numbers(rows, column)
    groups = by_trajectory(frictionless)
    if len(groups) != 63 + 2:
        fail(f"frictionless portrait has {len(groups)} trajectories, expected 65")
    if sum(1 for g in groups.values() if g[0]["kind"] == "separatrix") != 2:
        fail("the two separatrix trajectories are missing")
    for rows in groups.values():
        # Energy E = omega^2/2 + 1 - cos(theta) is conserved without friction (RK4 dt = 0.01).
        energy = numbers(rows, "energy")
        if max(energy) - min(energy) > 1e-6:
            fail(f"frictionless trajectory {rows[0]['trajectory']} drifts in energy")
        for row in rows:
            e = float(row["omega"]) ** 2 / 2 + 1 - math.cos(float(row["theta"]))
            if abs(e - float(row["energy"])) > 1e-8:
                fail("energy column does not match the state")
        if rows[0]["kind"] == "separatrix" and abs(energy[0] - 2) > 1e-12:
            fail("separatrix trajectory does not start at E = 2")
    for rows in by_trajectory(damped).values():
        # With friction b > 0, dE/dt = -b omega^2 <= 0: energy never grows.
        energy = numbers(rows, "energy")
        if any(b > a + 1e-9 for a, b in zip(energy, energy[1:])):
            fail(f"damped trajectory {rows[0]['trajectory']} gains energy")
        theta0, omega0 = float(rows[0]["theta"]), float(rows[0]["omega"])
        at_equilibrium = omega0 == 0 and abs(math.sin(theta0)) < 1e-9
        if not at_equilibrium and energy[-1] > energy[0] - 1e-3:
            fail(f"damped trajectory {rows[0]['trajectory']} does not lose energy")
    equilibria = read_csv(directory, "pendulum_equilibria.csv",
                          ["case", "name", "theta", "omega", "type", "eigenvalue1_real",
                           "eigenvalue1_imag", "eigenvalue2_real", "eigenvalue2_imag"])
    types = {(row["case"], row["name"]): row["type"] for row in equilibria}
    expected = {("frictionless", "hanging"): "center", ("frictionless", "inverted"): "saddle",
                ("damped", "hanging"): "stable focus", ("damped", "inverted"): "saddle"}
    if types != expected:
        fail(f"equilibrium types {types}, expected {expected}")



def check_cart_pole_free(directory):
    run = read_csv(directory, "cart_pole_free_run.csv",
                   ["method", "rtol", "atol", "pendulum_mass", "cart_mass", "pivot_to_center",
                    "inertia", "gravity", "theta0", "t_end", "accepted_steps", "rhs_evaluations"])[0]
    m, M, L, J, g = (float(run[k]) for k in ("pendulum_mass", "cart_mass", "pivot_to_center",
                                              "inertia", "gravity"))
    tolerance = max(float(run["rtol"]), float(run["atol"]))
    steps = int(run["accepted_steps"])
    theta0 = float(run["theta0"])
    rows = read_csv(directory, "cart_pole_free.csv",
                    ["t", "theta", "omega", "y", "v", "energy", "momentum"])
    t, theta, omega, y, v, energy, momentum = (numbers(rows, c) for c in
                                               ("t", "theta", "omega", "y", "v", "energy",
                                                "momentum"))
    if len(rows) != 1001 or t[0] != 0 or abs(t[-1] - float(run["t_end"])) > 1e-12:
        fail(f"cart_pole_free.csv: {len(rows)} samples over [{t[0]}, {t[-1]}], expected 1001")
    if any(b <= a for a, b in zip(t, t[1:])):
        fail("cart_pole_free.csv: times not increasing")
    if abs(theta[0] - theta0) > 1e-15 or any(abs(x) > 0 for x in (omega[0], y[0], v[0])):
        fail("the run does not start at rest at theta0")
    # E and p recomputed from the state (MODELS.md section 3) must match the columns.
    for i in range(len(rows)):
        c = math.cos(theta[i])
        e = ((M + m) * v[i] ** 2 / 2 + m * L * v[i] * omega[i] * c
             + (J + m * L * L) * omega[i] ** 2 / 2 + m * g * L * c)
        p = (M + m) * v[i] + m * L * omega[i] * c
        if abs(e - energy[i]) > 1e-9 or abs(p - momentum[i]) > 1e-9:
            fail(f"row {i + 2}: energy/momentum columns do not match the state")
    # Conservation within what the method can deliver: each accepted step commits an error of
    # at most ~tol in the weighted norm; they add up at worst linearly over the steps, and the
    # invariants' sensitivity to the state is bounded by their scales (3 m g L for E: the
    # kinetic energy never exceeds 2 m g L; (M + m) |v| + m L |omega| for p). Factor 10: slack.
    energy_bound = 10 * steps * tolerance * 3 * m * g * L
    momentum_scale = max((M + m) * abs(a) + m * L * abs(b) for a, b in zip(v, omega))
    momentum_bound = 10 * steps * tolerance * momentum_scale
    energy_drift = max(abs(e - energy[0]) for e in energy)
    momentum_drift = max(abs(p - momentum[0]) for p in momentum)
    if energy_drift > energy_bound:
        fail(f"energy drifts by {energy_drift:.3g} J > {energy_bound:.3g} J")
    if abs(momentum[0]) > 1e-15 or momentum_drift > momentum_bound:
        fail(f"momentum leaves 0 by {momentum_drift:.3g} > {momentum_bound:.3g} kg m/s")
    # The pole falls: it passes below the horizontal, and with E and p = 0 conserved it swings
    # up to the mirror position 2 pi - theta0 (at the turning point theta' = y' = 0).
    if max(abs(a) for a in theta) <= math.pi / 2:
        fail("the pole never falls past pi/2")
    if abs(max(theta) - (2 * math.pi - theta0)) > 1e-3:
        fail(f"the pole swings to {max(theta):.5f} rad, expected 2 pi - theta0")
    # p = d/dt [(M + m) y + m L sin(theta)] = 0: the centre of mass stays put.
    for a, b in zip(theta, y):
        if abs(b - m * L * (math.sin(theta0) - math.sin(a)) / (M + m)) > 1e-7:
            fail("the cart does not keep the centre of mass fixed")


def matrix(entries, name):
    cells = [(int(r["row"]), int(r["column"]), float(r["real"])) for r in entries
             if r["quantity"] == name]
    if not cells:
        fail(f"cart_pole_lqr_design.csv has no {name}")
    rows, cols = max(c[0] for c in cells) + 1, max(c[1] for c in cells) + 1
    out = [[0.0] * cols for _ in range(rows)]
    for i, j, value in cells:
        out[i][j] = value
    return out


def mat_mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(len(b))) for j in range(len(b[0]))]
            for i in range(len(a))]


def mat_add(*terms):
    return [[sum(t[i][j] for t in terms) for j in range(len(terms[0][0]))]
            for i in range(len(terms[0]))]


def transpose(a):
    return [list(row) for row in zip(*a)]


def scale(a, factor):
    return [[factor * x for x in row] for row in a]


def frobenius(a):
    return math.sqrt(sum(x * x for row in a for x in row))


def characteristic_polynomial(a):
    """Coefficients [1, c1, ..., cn] of det(sI - a), by the Faddeev-LeVerrier recursion."""
    n = len(a)
    identity = [[float(i == j) for j in range(n)] for i in range(n)]
    coefficients = [1.0]
    m = [[0.0] * n for _ in range(n)]
    for k in range(1, n + 1):
        m = mat_add(mat_mul(a, m), scale(identity, coefficients[-1]))
        am = mat_mul(a, m)
        coefficients.append(-sum(am[i][i] for i in range(n)) / k)
    return coefficients


def check_cart_pole_lqr(directory):
    design = read_csv(directory, "cart_pole_lqr_design.csv",
                      ["quantity", "row", "column", "real", "imag"])
    scalar = {r["quantity"]: float(r["real"]) for r in design}
    m, M, L, J, g = (scalar[k] for k in ("pendulum_mass", "cart_mass", "pivot_to_center",
                                         "inertia", "gravity"))
    A, B, Q, R, P, K = (matrix(design, n) for n in ("A", "B", "Q", "R", "P", "K"))
    r = R[0][0]
    # A and B at upright, derived by hand from (A.41)-(A.44) with k = 0:
    # Delta0 = (J + m L^2)(m + M) - m^2 L^2.
    delta0 = (J + m * L * L) * (m + M) - (m * L) ** 2
    expected_a = [[0, 1, 0, 0], [(m + M) * m * g * L / delta0, 0, 0, 0], [0, 0, 0, 1],
                  [-(m * L) ** 2 * g / delta0, 0, 0, 0]]
    expected_b = [[0], [-m * L / delta0], [0], [(J + m * L * L) / delta0]]
    for got, want, name in ((A, expected_a, "A"), (B, expected_b, "B")):
        if frobenius(mat_add(got, scale(want, -1))) > 1e-12 * frobenius(want):
            fail(f"{name} does not match the linearisation of (A.41)-(A.44) at upright")
    # P solves the Riccati equation, is symmetric positive definite, and K = R^-1 B'P.
    residual = mat_add(mat_mul(transpose(A), P), mat_mul(P, A),
                       scale(mat_mul(mat_mul(P, B), mat_mul(transpose(B), P)), -1 / r), Q)
    if frobenius(residual) > 1e-10 * frobenius(Q):
        fail(f"Riccati residual {frobenius(residual) / frobenius(Q):.2e} (relative) too large")
    if frobenius(mat_add(P, scale(transpose(P), -1))) > 1e-12 * frobenius(P):
        fail("P is not symmetric")
    minors = [P[0][0], P[0][0] * P[1][1] - P[0][1] * P[1][0]]
    if min(minors) <= 0 or characteristic_polynomial(scale(P, -1))[-1] <= 0:  # det(P) > 0
        fail("P is not positive definite")
    if frobenius(mat_add(K, scale(mat_mul(transpose(B), P), -1 / r))) > 1e-9 * frobenius(K):
        fail("K is not R^-1 B'P")
    # A - BK is Hurwitz: Routh-Hurwitz on s^4 + c1 s^3 + c2 s^2 + c3 s + c4, computed here.
    _, c1, c2, c3, c4 = characteristic_polynomial(mat_add(A, scale(mat_mul(B, K), -1)))
    if not (min(c1, c2, c3, c4) > 0 and c1 * c2 > c3 and c1 * c2 * c3 > c3 * c3 + c1 * c1 * c4):
        fail("A - BK is not Hurwitz (Routh-Hurwitz)")
    closed = [r for r in design if r["quantity"] == "closed_loop_eigenvalue"]
    if len(closed) != 4 or any(float(r["real"]) >= 0 for r in closed):
        fail("closed-loop eigenvalues missing or not in the left half-plane")
    # Open loop: det(sI - A) = s^2 (s^2 - A21), a saddle with eigenvalues +-sqrt(A21).
    open_loop = sorted(float(r["real"]) for r in design if r["quantity"] == "open_loop_eigenvalue")
    if abs(open_loop[-1] - math.sqrt(expected_a[1][0])) > 1e-9:
        fail("the open-loop unstable eigenvalue is not sqrt(A21)")

    limit = scalar["force_limit"]
    rows = read_csv(directory, "cart_pole_lqr_recovery.csv",
                    ["case", "theta0", "t", "theta", "omega", "y", "v", "force"])
    for case in ("unlimited", "saturated"):
        part = [row for row in rows if row["case"] == case]
        if len(part) < 100:
            fail(f"recovery run '{case}' is missing or short")
        for row in part:
            x = [float(row[c]) for c in ("theta", "omega", "y", "v")]
            u = -sum(k * xi for k, xi in zip(K[0], x))
            if case == "saturated":
                u = max(-limit, min(limit, u))
            # (the state is written with 15 significant digits, |K| ~ 200)
            if abs(u - float(row["force"])) > 1e-9 * max(1, abs(u)):
                fail(f"recovery '{case}': force is not the feedback law at t = {row['t']}")
        last = part[-1]
        if max(abs(float(last[c])) for c in ("theta", "omega", "y", "v")) > 1e-3:
            fail(f"recovery '{case}' does not end upright at rest")
    region = read_csv(directory, "cart_pole_lqr_region.csv",
                      ["case", "theta0", "recovered", "peak_force", "peak_cart_travel"])
    for case in ("unlimited", "saturated"):
        part = [row for row in region if row["case"] == case]
        if len(part) != 156:
            fail(f"region sweep '{case}' has {len(part)} angles, expected 156")
        for row in part:
            if float(row["theta0"]) <= 0.2 + 1e-9 and row["recovered"] != "1":
                fail(f"'{case}': the small tilt {row['theta0']} rad does not recover")
            if case == "saturated" and float(row["peak_force"]) > limit + 1e-9:
                fail("saturated run exceeds the force limit")
        if all(row["recovered"] == "1" for row in part):
            fail(f"'{case}': every tilt up to 1.56 rad recovers; the sweep shows no boundary")


def check_integrator_comparison(directory):
    rows = read_csv(directory, "integrator_work_precision.csv",
                    ["method", "kind", "tolerance_or_dt", "rhs_evaluations", "steps", "max_error"])
    methods = defaultdict(list)
    for row in rows:
        methods[row["method"]].append(row)
    adaptive = [name for name, part in methods.items() if part[0]["kind"] == "adaptive"]
    if len(adaptive) < 4 or "classic Runge-Kutta 4" not in methods:
        fail(f"work-precision data for {sorted(methods)}: adaptive methods or RK4 missing")
    for name in adaptive:
        part = methods[name]
        tolerance, evals = numbers(part, "tolerance_or_dt"), numbers(part, "rhs_evaluations")
        error = numbers(part, "max_error")
        if tolerance[0] != 1e-3 or tolerance[-1] > 1e-10 * 1.001 or len(part) < 15:
            fail(f"{name}: tolerance sweep incomplete")
        if evals[-1] < 3 * evals[0]:
            fail(f"{name}: a tighter tolerance does not cost more evaluations")
        # The global error over about 14 swings follows the tolerance: proportionality within
        # a factor 3e4 (the accumulated error exceeds the per-step tolerance by 1e3-1e4 here).
        for tol, err in zip(tolerance, error):
            if tol <= 1e-5 and err > 3e4 * tol:
                fail(f"{name}: error {err:.2e} at tolerance {tol:.0e}")
        if error[-1] > 1e-5:
            fail(f"{name}: tightest tolerance still has error {error[-1]:.2e}")
    # Fixed-step RK4 is of order 4: every halving of dt reduces the error (until rounding, near
    # 1e-11 here), and between errors 1e-3 and 1e-10 the observed order is at least 4 (on this
    # problem it is higher before the asymptotic regime). Reaching 1e-10 also validates the
    # exact solution the example computes (a wrong one would stall the error).
    rk4 = methods["classic Runge-Kutta 4"]
    dt, error = numbers(rk4, "tolerance_or_dt"), numbers(rk4, "max_error")
    if any(b >= a for a, b in zip(error, error[1:]) if b > 1e-10):
        fail(f"RK4 error {error} does not fall as dt halves")
    window = [(h, e) for h, e in zip(dt, error) if 1e-10 < e < 1e-3]
    if len(window) < 3:
        fail("RK4 sweep does not span errors 1e-3 .. 1e-10")
    (h0, e0), (h1, e1) = window[0], window[-1]
    order = math.log(e0 / e1) / math.log(h0 / h1)
    if order < 3.8:
        fail(f"RK4 observed order {order:.2f} < 4")
    if error[-1] > 1e-10:
        fail(f"RK4 at dt = {dt[-1]} has error {error[-1]:.2e}: exact solution or method wrong")

    drift = read_csv(directory, "integrator_energy_drift.csv", ["method", "t", "energy_error"])
    series = defaultdict(list)
    for row in drift:
        series[row["method"]].append((float(row["t"]), float(row["energy_error"])))
    for name in ("classic Runge-Kutta 4", "semi-implicit Euler", "Stormer-Verlet"):
        points = series.get(name)
        if not points or points[-1][0] < 9.9e3:
            fail(f"energy drift of {name} missing or short")
        t_end = points[-1][0]
        early = max(e for t, e in points if t <= t_end / 10)
        late = max(e for t, e in points if t >= 0.9 * t_end)
        first_half = max(e for t, e in points if t <= t_end / 2)
        second_half = max(e for t, e in points if t > t_end / 2)
        if name == "classic Runge-Kutta 4":
            # RK4 is not symplectic: its energy error grows (about linearly) with time.
            if late < 5 * early:
                fail(f"RK4 energy error does not grow: {early:.2e} -> {late:.2e}")
        else:
            # Symplectic methods: a bounded error, O(dt) for Euler, O(dt^2) for Verlet.
            bound = 0.2 if name == "semi-implicit Euler" else 0.01
            if second_half > 1.5 * first_half or second_half > bound:
                fail(f"{name}: energy error not bounded ({first_half:.2e}, {second_half:.2e})")


def cubic_has_three_real_roots(a, b, c, d):
    return 18 * a * b * c * d - 4 * b ** 3 * d + b * b * c * c - 4 * a * c ** 3 - 27 * a * a * d * d > 0


def check_duffing(directory):
    series = read_csv(directory, "duffing_time_series.csv", ["t", "y", "v", "force"])
    if len(series) != 3001:
        fail(f"duffing_time_series.csv has {len(series)} rows, expected 3001")
    for row in series:
        t, y = float(row["t"]), float(row["y"])
        if abs(float(row["force"]) - 7.5 * math.cos(t)) > 1e-9 or abs(y) > 5:
            fail(f"time series row at t = {t}: force or bound wrong")
    section = read_csv(directory, "duffing_poincare.csv", ["n", "t", "y", "v"])
    if len(section) != 2000:
        fail(f"Poincare section has {len(section)} points, expected 2000")
    cells = set()
    for row in section:
        n, t, y, v = int(row["n"]), float(row["t"]), float(row["y"]), float(row["v"])
        if abs(t - 2 * math.pi * n) > 1e-9 * t:
            fail(f"section point {n} is not at t = 2 pi n")
        # Ueda's attractor at phase 0 lies in about 1.5 < y < 3.5, -4.5 < y' < 6.
        if not (1 < y < 4 and -5 < v < 7):
            fail(f"section point {n} = ({y}, {v}) is off Ueda's attractor")
        cells.add((round(y / 0.05), round(v / 0.05)))
    # A periodic response would revisit a few points; a chaotic one fills many cells.
    if len(cells) < 300:
        fail(f"the Poincare section occupies only {len(cells)} cells: not chaotic")

    rows = read_csv(directory, "duffing_sweep.csv",
                    ["case", "force", "mass", "damping", "stiffness", "nonlinearity",
                     "frequency", "amplitude"])
    m, c, k, a = (float(rows[0][n]) for n in ("mass", "damping", "stiffness", "nonlinearity"))
    cases = {}
    for name in ("up", "down", "small_force"):
        part = {round(float(r["frequency"]), 9): r for r in rows if r["case"] == name}
        if len(part) != 51:
            fail(f"sweep '{name}' has {len(part)} frequencies, expected 51")
        cases[name] = part
    force = float(next(iter(cases["up"].values()))["force"])
    # Harmonic balance: three steady states where the cubic in Y^2
    # 9/16 b^2 z^3 + 3/2 b d z^2 + (d^2 + c^2 w^2) z - A^2 (b = k a^2, d = k - m w^2) has three
    # real roots; the sweeps may disagree there (and one grid step beside) and nowhere else.
    beta = k * a * a
    band = [w for w in cases["up"] if cubic_has_three_real_roots(
        9 / 16 * beta ** 2, 1.5 * beta * (k - m * w * w), (k - m * w * w) ** 2 + (c * w) ** 2,
        -force ** 2)]
    if not band:
        fail("harmonic balance predicts no hysteresis band for these parameters")
    low, high = min(band), max(band)
    differ = 0
    for w in cases["up"]:
        up, down = float(cases["up"][w]["amplitude"]), float(cases["down"][w]["amplitude"])
        gap = abs(up - down) / max(up, down)
        if low - 0.051 <= w <= high + 0.051:
            differ += gap > 0.1
        elif gap > 0.03:
            fail(f"sweeps differ by {100 * gap:.1f}% at w = {w}, outside the band [{low}, {high}]")
    if differ < 0.8 * len(band):
        fail(f"the sweeps differ at only {differ} of the {len(band)} frequencies of the band")
    for w, row in cases["small_force"].items():
        small = float(row["force"])
        linear = small / math.sqrt((k - m * w * w) ** 2 + (c * w) ** 2)
        if abs(float(row["amplitude"]) / linear - 1) > 0.01:
            fail(f"small-force amplitude at w = {w} is not the linear A/sqrt(...)")

def check_stick_slip(directory):
    g = 9.81
    free = read_csv(directory, "stick_slip_free.csv", ["case", "t", "y", "v", "mode"])
    hybrid = [r for r in free if r["case"] == "hybrid"]
    smooth = [r for r in free if r["case"] == "regularized"]
    if not hybrid or not smooth:
        fail("stick_slip_free.csv lacks the hybrid or the regularized run")
    for rows in (hybrid, smooth):
        for column in ("t", "y", "v"):
            numbers(rows, column)
    # Coulomb decay (MODELS.md section 2, m = k = 1, mu_k = 0.1): turning points 5.5,
    # -3.538, 1.576, 0.386 at t = 0, pi, 2 pi, 3 pi; stuck for good after 3 pi.
    expected = [5.5]
    while abs(expected[-1]) > 0.15 * g:
        y = expected[-1]
        expected.append(-y + 2 * 0.1 * g * (1 if y > 0 else -1))
    for n, y_n in enumerate(expected):
        t_n = n * math.pi
        near = min(hybrid, key=lambda r: abs(float(r["t"]) - t_n))
        # Samples every 0.01 s: near a turning point y changes by at most ~v dt + a dt^2.
        if abs(float(near["y"]) - y_n) > 2e-3:
            fail(f"hybrid turning point {n}: y = {near['y']} at t = {near['t']}, expected {y_n:.4f}")
    stuck = [r for r in hybrid if r["mode"] == "stuck"]
    if not stuck or float(stuck[0]["t"]) < 3 * math.pi - 0.02:
        fail("the hybrid run does not stick after the last turning point")
    if any(float(r["v"]) != 0.0 or abs(float(r["y"]) - expected[-1]) > 1e-6 for r in stuck):
        fail("the stuck mass moves")
    # The regularized law cannot hold the mass: it keeps creeping where the hybrid one sticks.
    last = smooth[-1]
    if abs(float(last["v"])) < 1e-6 or abs(float(last["y"])) >= abs(expected[-1]):
        fail("the regularized run does not creep towards y = 0")

    driven = read_csv(directory, "stick_slip_driven.csv", ["case", "t", "y", "v", "u", "mode"])
    hybrid = [r for r in driven if r["case"] == "hybrid"]
    for column in ("t", "y", "v", "u"):
        numbers(driven, column)
    stuck = [r for r in hybrid if r["mode"] == "stuck"]
    if len(stuck) < 10:
        fail("the driven run shows no stick phases")
    for r in stuck:
        # Stuck: exactly at rest, and the net force within the static limit mu_s m g.
        if float(r["v"]) != 0.0 or abs(float(r["u"]) - float(r["y"])) > 0.3 * g + 1e-9:
            fail(f"driven run stuck at t = {r['t']} with v = {r['v']}, net force out of the band")
    if not any(r["mode"] == "slip+" for r in hybrid) or not any(r["mode"] == "slip-" for r in hybrid):
        fail("the driven run does not slip both ways")
    # A limit cycle: after the transient, the state repeats every forcing period (4 pi).
    period = 4 * math.pi
    times = numbers(hybrid, "t")
    t_end = times[-1]
    ys, vs = numbers(hybrid, "y"), numbers(hybrid, "v")

    def state_at(t):
        # Linear interpolation between the 0.02 s samples (error ~ |y''| dt^2 / 8 ~ 1e-3).
        i = max(1, min(len(times) - 1, next(k for k, tk in enumerate(times) if tk >= t)))
        w = (t - times[i - 1]) / (times[i] - times[i - 1])
        return ys[i - 1] + w * (ys[i] - ys[i - 1]), vs[i - 1] + w * (vs[i] - vs[i - 1])
    for t in (t_end - 1.3, t_end - 5.1):
        a, b = state_at(t), state_at(t - period)
        if abs(a[0] - b[0]) > 1e-2 or abs(a[1] - b[1]) > 2e-2:
            fail(f"the driven motion is not periodic near t = {t:.2f}: {a} vs {b}")


def check_double_pendulum(directory):
    run = read_csv(directory, "double_pendulum_run.csv",
                   ["m1", "m2", "l1", "l2", "g", "theta1_0", "theta2_0", "t_end", "dt", "rtol"])[0]
    m1, m2, l1, l2, g = (float(run[k]) for k in ("m1", "m2", "l1", "l2", "g"))
    rows = read_csv(directory, "double_pendulum_trajectory.csv",
                    ["method", "t", "theta1", "theta2", "omega1", "omega2", "energy"])
    methods = {}
    for row in rows:
        methods.setdefault(row["method"], []).append(row)
    if set(methods) != {"reference DOP853", "RK4", "Stormer-Verlet", "Rodas4"}:
        fail(f"double_pendulum_trajectory.csv has methods {sorted(methods)}")

    def energy(r):
        t1, t2, w1, w2 = (float(r[k]) for k in ("theta1", "theta2", "omega1", "omega2"))
        kinetic = (0.5 * (m1 + m2) * l1 * l1 * w1 * w1 + 0.5 * m2 * l2 * l2 * w2 * w2
                   + m2 * l1 * l2 * math.cos(t1 - t2) * w1 * w2)
        return kinetic - (m1 + m2) * g * l1 * math.cos(t1) - m2 * g * l2 * math.cos(t2)
    # Energy bounds: DOP853 at 1e-12 and RK4 at dt = 1e-3 (local error (w dt)^5) keep it to
    # ~1e-9 and ~1e-7 J; Stormer-Verlet's error is O(dt^2) ~ 1e-3 J, bounded; Rodas4 at 1e-9.
    bounds = {"reference DOP853": 1e-8, "RK4": 1e-5, "Stormer-Verlet": 1e-2, "Rodas4": 1e-5}
    for method, part in methods.items():
        if len(part) != 2001:
            fail(f"{method}: {len(part)} samples, expected 2001")
        for r in part:
            if abs(energy(r) - float(r["energy"])) > 1e-9 * (1 + abs(energy(r))):
                fail(f"{method}: energy column does not match the state at t = {r['t']}")
        e = numbers(part, "energy")
        if max(abs(x - e[0]) for x in e) > bounds[method]:
            fail(f"{method}: energy drifts by {max(abs(x - e[0]) for x in e):.3g} J")
    flips = read_csv(directory, "double_pendulum_flip.csv",
                     ["method", "t", "theta1", "theta2", "omega1", "omega2"])
    for r in flips:
        if abs(abs(float(r["theta2"])) - math.pi) > 1e-9:
            fail(f"{r['method']}: flip event at theta2 = {r['theta2']}, not +-pi")
    times = [float(r["t"]) for r in flips]
    if len(times) != 2 or abs(times[0] - times[1]) > 1e-4:
        fail(f"the flip times {times} disagree")
    # Small oscillations: w^2 = [g M L -+ g sqrt(M (M L^2 - 4 m1 l1 l2))] / (2 m1 l1 l2),
    # M = m1 + m2, L = l1 + l2 (det(K - w^2 M0) = 0).
    big_m, big_l = m1 + m2, l1 + l2
    root = g * math.sqrt(big_m * (big_m * big_l ** 2 - 4 * m1 * l1 * l2))
    expected = {"slow": math.sqrt((g * big_m * big_l - root) / (2 * m1 * l1 * l2)),
                "fast": math.sqrt((g * big_m * big_l + root) / (2 * m1 * l1 * l2))}
    modes = read_csv(directory, "double_pendulum_modes.csv",
                     ["mode", "eigenvalue_real", "omega_linearized", "omega_closed_form"])
    if {r["mode"] for r in modes} != set(expected):
        fail("the two normal modes are missing")
    for r in modes:
        if abs(float(r["omega_linearized"]) / expected[r["mode"]] - 1) > 1e-10:
            fail(f"{r['mode']} mode: w = {r['omega_linearized']}, expected {expected[r['mode']]}")
        if abs(float(r["eigenvalue_real"])) > 1e-9:
            fail(f"{r['mode']} mode is not a centre")


def check_cart_pole_swing_up(directory):
    rows = read_csv(directory, "cart_pole_swing_up.csv",
                    ["t", "theta", "theta_dot", "y", "y_dot", "force", "phase"])
    theta, theta_dot, force = (numbers(rows, c) for c in ("theta", "theta_dot", "force"))
    if abs(theta[0] - math.pi) > 1e-9 or abs(theta_dot[0]) > 1e-12:
        fail("the swing-up does not start hanging at rest")
    if max(abs(f) for f in force) > 20 + 1e-9:
        fail("the force leaves |F| <= 20 N")
    if abs(theta[-1]) >= 0.01 or abs(theta_dot[-1]) >= 0.05:
        fail(f"not upright at the end: theta = {theta[-1]}, theta' = {theta_dot[-1]}")
    costs = numbers(read_csv(directory, "cart_pole_swing_up_cost.csv",
                             ["iteration", "cost", "mu", "step"]), "cost")
    if any(b >= a for a, b in zip(costs, costs[1:])):
        fail("the iLQR cost does not decrease at every recorded iteration")
    if costs[-1] > 0.2 * costs[0]:
        fail("iLQR reduced the cost by less than a factor of 5")


def check_pendulum_ekf(directory):
    columns = ["t", "theta", "theta_dot", "measured_theta", "estimated_theta",
               "estimated_theta_dot", "sigma_theta", "sigma_theta_dot"]
    rows = read_csv(directory, "pendulum_ekf.csv", columns)
    data = {c: numbers(rows, c) for c in columns}
    for state, sigma in (("theta", "sigma_theta"), ("theta_dot", "sigma_theta_dot")):
        errors = [abs(e - x) for e, x in zip(data["estimated_" + state], data[state])]
        inside = sum(err <= 3 * s for err, s in zip(errors, data[sigma])) / len(errors)
        if inside < 0.95:
            fail(f"only {inside:.1%} of the {state} errors are inside 3 sigma")
    late = [i for i, t in enumerate(data["t"]) if t >= 5.0]
    rms = math.sqrt(sum((data["estimated_theta_dot"][i] - data["theta_dot"][i]) ** 2
                        for i in late) / len(late))
    if rms > 0.1:
        fail(f"the velocity estimate's RMS error {rms:.3f} rad/s is not below 0.1 rad/s")


def check_parameter_identification(directory):
    estimates = read_csv(directory, "parameter_identification_estimates.csv",
                         ["case", "parameter", "true", "estimate", "standard_error"])
    cases = {r["case"] for r in estimates}
    if cases != {"pendulum", "stribeck_mass_spring"}:
        fail(f"estimates for {sorted(cases)}, expected the pendulum and the Stribeck mass-spring")
    for r in estimates:
        error = float(r["standard_error"])
        if not (math.isfinite(error) and error > 0):
            fail(f"{r['parameter']}: standard error {error} is not positive and finite")
        if abs(float(r["estimate"]) - float(r["true"])) > 4 * error:
            fail(f"{r['parameter']}: estimate more than four standard errors from the truth")
    rows = read_csv(directory, "parameter_identification_data.csv",
                    ["case", "t", "measured", "true", "fitted", "initial"])
    for case, noise in (("pendulum", 0.02), ("stribeck_mass_spring", 0.005)):
        part = [r for r in rows if r["case"] == case]
        rms = math.sqrt(sum((float(r["measured"]) - float(r["fitted"])) ** 2 for r in part)
                        / len(part))
        if abs(rms / noise - 1) > 0.15:
            fail(f"{case}: residual RMS {rms:.4g} is not the noise level {noise}")
    history = read_csv(directory, "parameter_identification_convergence.csv",
                       ["case", "iteration", "cost", "lambda"])
    for case in cases:
        costs = [float(h["cost"]) for h in history if h["case"] == case]
        if any(b >= a for a, b in zip(costs, costs[1:])):
            fail(f"{case}: the cost does not decrease at every accepted iteration")


def check_basin_file(directory, name, limited, odd):
    """The basin map in `name`: complete, consistent, mirror-symmetric; with the force limit
    (limited) the fast-falling far states are lost. Returns {(theta0, omega0): stabilised}."""
    rows = read_csv(directory, name,
                    ["theta0", "omega0", "outcome", "stabilised", "t_end", "final_norm",
                     "accepted_steps"])
    n = round(math.sqrt(len(rows)))
    if n * n != len(rows) or (odd and n % 2 == 0) or n < 21:
        kind = "an odd" if odd else "a"
        fail(f"{name} has {len(rows)} rows: not {kind} square grid of >= 21 x 21")
    theta, omega = numbers(rows, "theta0"), numbers(rows, "omega0")
    t_end, norm = numbers(rows, "t_end"), numbers(rows, "final_norm")
    horizon = max(t_end)
    grid = {}
    for r, th, om, t, x in zip(rows, theta, omega, t_end, norm):
        settled = r["stabilised"] == "1"
        grid[(round(th, 6), round(om, 6))] = settled
        if settled and not (r["outcome"] == "stabilised" and t == horizon and x < 1e-3):
            fail(f"{name}: ({th}, {om}) is marked stabilised but ends at t = {t} with |x| = {x}")
        if r["outcome"] == "fell" and not t < horizon:
            fail(f"{name}: ({th}, {om}) fell but its run reached the horizon")
        if r["outcome"] == "failed":
            fail(f"{name}: the integration from ({th}, {om}) failed numerically")
    # The closed loop is odd, f(-x) = -f(x), and so is the grid: the map is symmetric
    # under (theta0, omega0) -> (-theta0, -omega0), exactly (IEEE negation is exact).
    for (th, om), settled in grid.items():
        mirror = grid.get((round(-th, 6) + 0.0, round(-om, 6) + 0.0))
        if mirror is None:
            fail(f"{name}: the grid has no mirror point of ({th}, {om})")
        if mirror != settled:
            fail(f"{name}: ({th}, {om}) and its mirror image are classified differently")
    # Near upright the regulator works: every state within 0.2 rad and 0.5 rad/s is stabilised
    # (the linearised closed loop is stable and the force stays below the limit there).
    near = [s for (th, om), s in grid.items() if abs(th) <= 0.2 and abs(om) <= 0.5]
    if not near or not all(near):
        fail(f"{name}: a state near upright is not stabilised")
    if limited:
        # Tilted more than 1.2 rad and falling further at more than 3 rad/s: 10 N cannot catch
        # it (the pole's angular momentum about the pivot grows faster than the force can
        # remove).
        far = [s for (th, om), s in grid.items() if abs(th) >= 1.2 and th * om >= 3 * abs(th)]
        if not far or any(far):
            fail(f"{name}: a state tilted beyond 1.2 rad and falling fast is reported stabilised")
    fraction = sum(grid.values()) / len(grid)
    if not 0.05 < fraction < 0.95:
        fail(f"{name}: {100 * fraction:.1f}% of the grid is stabilised: the map shows no boundary")
    return grid


def check_cart_pole_basin(directory):
    check_basin_file(directory, "cart_pole_basin.csv", limited=True, odd=True)


def check_cart_pole_basin_mpi(directory):
    limited = check_basin_file(directory, "cart_pole_basin_mpi.csv", limited=True, odd=False)
    free = check_basin_file(directory, "cart_pole_basin_mpi_unlimited.csv", limited=False,
                            odd=False)
    if limited.keys() != free.keys():
        fail("the limited and unlimited grids differ")
    # The limit only removes force: the unlimited regulator, whose force is the limited one's
    # wherever |K x| <= 10 N, stabilises strictly more of the grid.
    if not sum(free.values()) > sum(limited.values()):
        fail("without the force limit the regulator stabilises no more initial states")


def duffing_harmonic_balance(m, c, k, a, w, force):
    """The smallest Y > 0 with Y^2 ((k - m w^2 + 3/4 k a^2 Y^2)^2 + (c w)^2) = A^2 (the
    small-amplitude branch), by a scan and bisection."""
    def g(z):
        return z * ((k - m * w * w + 0.75 * k * a * a * z) ** 2 + (c * w) ** 2) - force ** 2
    low, step = 0.0, 1e-4
    while g(low + step) < 0:
        low += step
    high = low + step
    for _ in range(100):
        mid = (low + high) / 2
        low, high = (mid, high) if g(mid) < 0 else (low, mid)
    return math.sqrt(low)


def check_duffing_bifurcation(directory, stem="duffing_bifurcation"):
    info = read_csv(directory, f"{stem}_period.csv",
                    ["amplitude", "period", "status", "mass", "damping", "stiffness",
                     "nonlinearity", "frequency"])
    rows = read_csv(directory, f"{stem}.csv", ["amplitude", "sample", "y", "v"])
    m, c, k, a, w = (float(info[0][name])
                     for name in ("mass", "damping", "stiffness", "nonlinearity", "frequency"))
    samples = defaultdict(list)
    for r in rows:
        samples[r["amplitude"]].append((float(r["y"]), float(r["v"])))
    if len(info) < 41 or len(samples) != len(info):
        fail(f"{len(info)} amplitudes, {len(samples)} with samples: expected the same, >= 41")
    counts = {len(s) for s in samples.values()}
    if len(counts) != 1 or min(counts) < 24:
        fail(f"sample counts per amplitude {sorted(counts)}: expected one count >= 24")
    periods = []
    for r in info:
        force, p = float(r["amplitude"]), int(r["period"])
        if r["status"] != "success":
            fail(f"A = {force}: the integration ended with '{r['status']}'")
        points = samples[r["amplitude"]]
        # Bounded: within a generous multiple of the cubic spring's static deflection under
        # the peak force, (A / (k a^2))^(1/3).
        bound = 3 * (force / (k * a * a)) ** (1 / 3) + 1
        if any(abs(y) > bound for y, _ in points):
            fail(f"A = {force}: |y| exceeds {bound:.3g}")
        if p >= 1:
            for j in range(len(points) - p):
                gap = max(abs(points[j][0] - points[j + p][0]),
                          abs(points[j][1] - points[j + p][1]))
                if gap > 1e-5:
                    fail(f"A = {force}: the samples do not repeat with the reported period {p}")
        periods.append((force, p))
        # The period-1 response at small A is the harmonic-balance single harmonic
        # y = Y cos(w t - phi): at t = 2 pi n / w, Y^2 = y^2 + (y'/w)^2. The higher harmonics
        # the single-harmonic balance ignores are O(Y^2) relative (3/32 k a^2 Y^2 / (m w^2)).
        if force <= 0.4:
            if p != 1:
                fail(f"A = {force} <= 0.4: response has period {p}, expected 1")
            y, v = points[-1]
            measured = math.hypot(y, v / w)
            predicted = duffing_harmonic_balance(m, c, k, a, w, force)
            if abs(measured / predicted - 1) > 1e-3 + 0.06 * (k * a * a) * predicted ** 2:
                fail(f"A = {force}: period-1 amplitude {measured:.6g}, harmonic balance "
                     f"{predicted:.6g}")
    if not any(p == 0 for _, p in periods):
        fail("no amplitude shows a chaotic (or long-period) response")
    if not any(p >= 2 for _, p in periods):
        fail("no amplitude shows a subharmonic (period >= 2) response")
    if sum(1 for force, _ in periods if force <= 0.4) < 2:
        fail("fewer than two amplitudes in the harmonic-balance range A <= 0.4")


CHECKS = {
    "pendulum_phase_portrait": check_pendulum_phase_portrait,
    "cart_pole_free": check_cart_pole_free,
    "cart_pole_lqr": check_cart_pole_lqr,
    "cart_pole_swing_up": check_cart_pole_swing_up,
    "pendulum_ekf": check_pendulum_ekf,
    "parameter_identification": check_parameter_identification,
    "integrator_comparison": check_integrator_comparison,
    "duffing": check_duffing,
    "stick_slip": check_stick_slip,
    "double_pendulum": check_double_pendulum,
    "cart_pole_basin": check_cart_pole_basin,
    "duffing_bifurcation": check_duffing_bifurcation,
    "cart_pole_basin_mpi": check_cart_pole_basin_mpi,
    "duffing_bifurcation_mpi": lambda d: check_duffing_bifurcation(d, "duffing_bifurcation_mpi"),
}

if __name__ == "__main__":
    if len(sys.argv) != 3 or sys.argv[1] not in CHECKS:
        fail(f"usage: check_output.py {{{','.join(CHECKS)}}} <output-directory>")
    CHECKS[sys.argv[1]](sys.argv[2])
    print(f"{sys.argv[1]}: output complete and physically sane")
