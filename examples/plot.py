#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Draws the figures of nldyn's examples from their CSV output.

Usage: plot.py <example-output-directory> <figure-directory>
Needs numpy and matplotlib (Debian: python3-matplotlib). Each figure is drawn only when its
example's CSV files are present, so the script works on a partial set of examples.
"""
import csv
import sys
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

DPI = 110


def read(path):
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


def trajectories(rows):
    groups = defaultdict(list)
    for row in rows:
        groups[row["trajectory"]].append(row)
    return groups


def pendulum_phase_portrait(data, figures):
    frictionless = data / "pendulum_frictionless.csv"
    damped = data / "pendulum_damped.csv"
    equilibria = data / "pendulum_equilibria.csv"
    if not (frictionless.exists() and damped.exists() and equilibria.exists()):
        return
    eq_rows = read(equilibria)
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.8), sharey=True)
    for ax, path, b, label in ((axes[0], frictionless, 0.0, "frictionless, b = 0"),
                               (axes[1], damped, 0.3, "damped, b = 0.3")):
        # Vector field of x1' = x2, x2' = -sin x1 - b x2 (Khalil (A.3)).
        theta, omega = np.meshgrid(np.linspace(-2 * np.pi, 2 * np.pi, 33), np.linspace(-3.2, 3.2, 21))
        u, v = omega, -np.sin(theta) - b * omega
        speed = np.hypot(u, v) + 1e-12
        ax.quiver(theta, omega, u / speed, v / speed, color="0.75", scale=45, width=0.002)
        for rows in trajectories(read(path)).values():
            th = np.array([float(r["theta"]) for r in rows])
            om = np.array([float(r["omega"]) for r in rows])
            keep = (np.abs(th) <= 2 * np.pi + 0.3) & (np.abs(om) <= 3.4)
            th, om = np.where(keep, th, np.nan), np.where(keep, om, np.nan)
            separatrix = rows[0]["kind"] == "separatrix"
            ax.plot(th, om, color="crimson" if separatrix else "tab:blue",
                    lw=1.8 if separatrix else 0.7)
        if b == 0:
            grid = np.linspace(-2 * np.pi, 2 * np.pi, 400)
            for sign in (1, -1):
                ax.plot(grid, sign * 2 * np.abs(np.cos(grid / 2)), color="crimson", lw=1.0, ls="--",
                        label="separatrix E = 2" if sign == 1 else None)
        case = "frictionless" if b == 0 else "damped"
        for row in eq_rows:
            if row["case"] != case:
                continue
            for shift in (-2 * np.pi, 0, 2 * np.pi):
                x = float(row["theta"]) + shift
                if abs(x) > 2 * np.pi + 1e-9:
                    continue
                saddle = row["type"] == "saddle"
                ax.plot(x, 0, "X" if saddle else "o", color="black", ms=8,
                        label=f'{row["name"]}: {row["type"]}' if shift == 0 else None)
        ax.set_xlim(-2 * np.pi, 2 * np.pi)
        ax.set_ylim(-3.2, 3.2)
        ax.set_xticks(np.arange(-2, 3) * np.pi)
        ax.set_xticklabels(["-2π", "-π", "0", "π", "2π"])
        ax.set_xlabel("angle θ = x1 [rad]")
        ax.set_title(f"Pendulum (A.3), {label}")
        ax.legend(loc="upper right", fontsize=8, framealpha=0.9)
    axes[0].set_ylabel("angular velocity x2 [rad per normalised time]")
    fig.tight_layout()
    fig.savefig(figures / "pendulum_phase_portrait.png", dpi=DPI)
    plt.close(fig)


FIGURES = [pendulum_phase_portrait]


def column(rows, name):
    return np.array([float(r[name]) for r in rows])


def cart_pole_free(data, figures):
    series, run = data / "cart_pole_free.csv", data / "cart_pole_free_run.csv"
    if not (series.exists() and run.exists()):
        return
    rows, info = read(series), read(run)[0]
    t, theta, y = column(rows, "t"), column(rows, "theta"), column(rows, "y")
    energy, momentum = column(rows, "energy"), column(rows, "momentum")
    m, M, L = (float(info[k]) for k in ("pendulum_mass", "cart_mass", "pivot_to_center"))
    fig, axes = plt.subplots(2, 2, figsize=(12, 6.4), sharex=True)
    ax = axes[0, 0]
    ax.plot(t, theta, color="tab:blue", label="θ(t)")
    for level in (0, np.pi, 2 * np.pi):
        ax.axhline(level, color="0.6", lw=0.8, ls=":")
    ax.axhspan(np.pi / 2, 3 * np.pi / 2, color="tab:orange", alpha=0.08,
               label="pole below the horizontal")
    ax.set_yticks(np.arange(0, 5) * np.pi / 2)
    ax.set_yticklabels(["0 upright", "π/2", "π hanging", "3π/2", "2π upright"])
    ax.set_ylabel("pole angle θ [rad]")
    ax.set_title(f"Cart-pole (A.41)-(A.44) released at θ0 = {float(info['theta0']):g} rad, F = 0")
    ax.set_ylim(-0.3, 2 * np.pi + 1.4)
    ax.legend(loc="upper center", fontsize=8, ncol=2)
    ax = axes[1, 0]
    ax.plot(t, y, color="tab:green", label="cart position y(t)")
    ax.plot(t, m * L * (np.sin(theta[0]) - np.sin(theta)) / (M + m), color="black", lw=1, ls="--",
            label="fixed centre of mass: y = mL(sin θ0 − sin θ)/(M+m)")
    ax.set_ylabel("cart position y [m]")
    ax.set_xlabel("time t [s]")
    ax.set_ylim(-0.06, 0.085)
    ax.legend(loc="upper center", fontsize=8, ncol=2)
    ax = axes[0, 1]
    ax.plot(t, energy - energy[0], color="tab:red")
    ax.set_ylabel("energy error E − E0 [J]")
    ax.set_title(f"Invariants E and p: {info['method'].split(' (')[-1].rstrip(')')}, "
                 f"rtol = atol = {float(info['rtol']):g}")
    ax.ticklabel_format(axis="y", style="sci", scilimits=(0, 0))
    ax = axes[1, 1]
    ax.plot(t, momentum, color="tab:purple")
    ax.set_ylabel("momentum p [kg m/s]")
    ax.set_xlabel("time t [s]")
    ax.ticklabel_format(axis="y", style="sci", scilimits=(0, 0))
    for a in axes.flat:
        a.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(figures / "cart_pole_free.png", dpi=DPI)
    plt.close(fig)


def cart_pole_lqr(data, figures):
    recovery, region = data / "cart_pole_lqr_recovery.csv", data / "cart_pole_lqr_region.csv"
    if not (recovery.exists() and region.exists()):
        return
    rows = read(recovery)
    styles = {"unlimited": ("tab:blue", "-", "unlimited force"),
              "saturated": ("tab:red", "--", "|F| ≤ 10 N")}
    fig, axes = plt.subplots(1, 3, figsize=(12, 4.0))
    for case, (color, ls, label) in styles.items():
        part = [r for r in rows if r["case"] == case]
        t = column(part, "t")
        for ax, name in zip(axes, ("theta", "y", "force")):
            ax.plot(t, column(part, name), color=color, ls=ls, label=label)
    theta0 = float(rows[0]["theta0"])
    axes[0].set_ylabel("pole angle θ [rad]")
    axes[0].set_title(f"LQR recovery from θ0 = {theta0:g} rad")
    axes[1].set_ylabel("cart position y [m]")
    axes[1].set_title("cart")
    axes[2].set_ylabel("cart force F = −Kx [N]")
    axes[2].set_title("control")
    axes[2].set_ylim(-20, 75)
    for ax in axes:
        ax.set_xlabel("time t [s]")
        ax.set_xlim(0, 6)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    fig.savefig(figures / "cart_pole_lqr_recovery.png", dpi=DPI)
    plt.close(fig)

    rows = read(region)
    fig, (bars, ax) = plt.subplots(2, 1, figsize=(9, 4.8), sharex=True,
                                   gridspec_kw={"height_ratios": [1, 2.4]})
    for level, (case, (color, ls, label)) in enumerate(styles.items()):
        part = [r for r in rows if r["case"] == case]
        theta0 = column(part, "theta0")
        ok = column(part, "recovered") > 0.5
        width = theta0[1] - theta0[0]
        bars.bar(theta0, 0.8, width=width, bottom=level - 0.4,
                 color=np.where(ok, "tab:green", "0.8"), linewidth=0)
        edge = theta0[ok & np.cumprod(ok).astype(bool)].max()
        bars.text(edge + 0.01, level, f"recovers up to {edge:.2f} rad", va="center", fontsize=8)
        travel = column(part, "peak_cart_travel")
        ax.plot(theta0[ok], travel[ok], color=color, ls=ls, marker="o", ms=2.5, label=label)
        ax.axvline(edge, color=color, lw=0.8, ls=":")
    bars.set_yticks([0, 1])
    bars.set_yticklabels([label for _, _, label in styles.values()])
    bars.set_ylim(-0.6, 1.6)
    bars.set_title("Cart-pole LQR: initial tilts from which the pole is upright again at t = 10 s "
                   "(green)", fontsize=11)
    ax.set_xlabel("initial tilt θ0 [rad] (pole and cart at rest)")
    ax.set_ylabel("largest cart excursion |y| [m]")
    ax.set_xlim(0, np.pi / 2)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left", title="recovered runs", title_fontsize=8)
    fig.tight_layout()
    fig.savefig(figures / "cart_pole_lqr_region.png", dpi=DPI)
    plt.close(fig)


def integrator_comparison(data, figures):
    work, drift = data / "integrator_work_precision.csv", data / "integrator_energy_drift.csv"
    if not (work.exists() and drift.exists()):
        return
    rows = read(work)
    fig, ax = plt.subplots(figsize=(9, 5.4))
    methods = list(dict.fromkeys(r["method"] for r in rows))
    markers = iter("osD^vP*Xh")
    for method in methods:
        part = [r for r in rows if r["method"] == method]
        evals, error = column(part, "rhs_evaluations"), column(part, "max_error")
        fixed = part[0]["kind"] == "fixed"
        label = f"{method}, fixed step dt" if fixed else method
        if method == "Rodas4":
            label += " (also 1 Jacobian per step)"
        ax.loglog(evals, error, marker=next(markers), ms=4, lw=1.2, ls="--" if fixed else "-",
                  color="black" if fixed else None, label=label)
        if method.startswith("Dormand-Prince 8"):
            for r in part[::4]:
                ax.annotate(f"{float(r['tolerance_or_dt']):.0e}",
                            (float(r["rhs_evaluations"]), float(r["max_error"])),
                            textcoords="offset points", xytext=(4, 4), fontsize=7, color="0.3")
    ax.set_xlabel("right-hand-side evaluations")
    ax.set_ylabel("global error: max over steps of ‖x − x_exact‖∞")
    ax.set_title("Work-precision: pendulum (A.4), θ0 = 2.5 rad, t ∈ [0, 100]\n"
                 "adaptive: rtol = atol = 1e-3 … 1e-13 (labels on DOP853); RK4: dt = 0.4 … 0.0016",
                 fontsize=11)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(figures / "integrator_work_precision.png", dpi=DPI)
    plt.close(fig)

    rows = read(drift)
    fig, ax = plt.subplots(figsize=(9, 4.6))
    colors = {"classic Runge-Kutta 4": "black", "semi-implicit Euler": "tab:orange",
              "Stormer-Verlet": "tab:blue"}
    for method in dict.fromkeys(r["method"] for r in rows):
        part = [r for r in rows if r["method"] == method]
        t, error = column(part, "t"), column(part, "energy_error")
        keep = t > 0
        color = colors.get(method)
        # The error oscillates within each swing; its running maximum shows the trend.
        ax.loglog(t[keep], error[keep], lw=0.4, color=color, alpha=0.3)
        ax.loglog(t[keep], np.maximum.accumulate(error[keep]), lw=2, color=color,
                  label=f"{method}: largest error so far", zorder=3)
    ax.set_xlabel("time t [normalised]")
    ax.set_ylabel("energy error |E − E0| (E0 = 1.80)")
    ax.set_ylim(1e-8, 0.3)
    ax.set_title("Long-run energy error, pendulum (A.4), θ0 = 2.5 rad, dt = 0.1")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(figures / "integrator_energy_drift.png", dpi=DPI)
    plt.close(fig)


def duffing_response_curve(m, c, k, a, force, w):
    """Harmonic balance y = Y cos(w t - phi): the roots Y of
    ((k - m w^2) + 3/4 k a^2 Y^2)^2 Y^2 + (c w Y)^2 = A^2, a cubic in Y^2."""
    d, beta = k - m * w * w, k * a * a
    roots = np.roots([9 / 16 * beta ** 2, 1.5 * beta * d, d * d + (c * w) ** 2, -force ** 2])
    z = np.sort(roots[(np.abs(roots.imag) < 1e-9) & (roots.real > 0)].real)
    return np.sqrt(z)


def duffing(data, figures):
    series, section, sweep = (data / "duffing_time_series.csv", data / "duffing_poincare.csv",
                              data / "duffing_sweep.csv")
    if not (series.exists() and section.exists() and sweep.exists()):
        return
    rows = read(series)
    t, y, v = column(rows, "t"), column(rows, "y"), column(rows, "v")
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2), gridspec_kw={"width_ratios": [2, 1]})
    axes[0].plot(t, y, color="tab:blue", lw=0.8)
    axes[0].set_xlabel("time t [s]")
    axes[0].set_ylabel("displacement y [m]")
    axes[0].set_title("Duffing (A.5), Ueda's chaotic case y'' + 0.05y' + y³ ≈ 7.5 cos t")
    axes[0].set_xlim(0, t[-1])
    axes[1].plot(y, v, color="tab:blue", lw=0.4)
    axes[1].set_xlabel("displacement y [m]")
    axes[1].set_ylabel("velocity y' [m/s]")
    axes[1].set_title("phase plane, same run")
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(figures / "duffing_time_series.png", dpi=DPI)
    plt.close(fig)

    rows = read(section)
    fig, ax = plt.subplots(figsize=(7.5, 5.4))
    ax.plot(column(rows, "y"), column(rows, "v"), ".", ms=1.5, color="tab:blue")
    ax.set_xlabel("displacement y [m]")
    ax.set_ylabel("velocity y' [m/s]")
    ax.set_title(f"Poincaré section at t = 2πn: Ueda's attractor ({len(rows)} periods)")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(figures / "duffing_poincare.png", dpi=DPI)
    plt.close(fig)

    rows = read(sweep)
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.6), gridspec_kw={"width_ratios": [3, 2]})
    first = rows[0]
    m, c, k, a = (float(first[n]) for n in ("mass", "damping", "stiffness", "nonlinearity"))
    for ax, cases, force in ((axes[0], ("up", "down"), float(first["force"])),
                             (axes[1], ("small_force",), None)):
        part = [r for r in rows if r["case"] == cases[0]]
        force = float(part[0]["force"])
        grid = np.linspace(0.5, 3.0, 600)
        branches = [duffing_response_curve(m, c, k, a, force, w) for w in grid]
        # Where there is one root it belongs to the upper branch below the three-root band and
        # to the lower one above it; inside the band the middle root is the unstable one.
        three = np.array([len(b) == 3 for b in branches])
        split = grid[three].mean() if three.any() else grid[-1] + 1
        one = np.array([b[0] if len(b) == 1 else np.nan for b in branches])
        high = np.where(three, [b[-1] for b in branches], np.where(grid < split, one, np.nan))
        low = np.where(three, [b[0] for b in branches], np.where(grid > split, one, np.nan))
        middle = np.where(three, [b[1] if len(b) == 3 else np.nan for b in branches], np.nan)
        ax.plot(grid, high, color="0.55", lw=1.2, label="harmonic balance, stable")
        ax.plot(grid, low, color="0.55", lw=1.2)
        ax.plot(grid, middle, color="0.55", lw=1.2, ls=":", label="harmonic balance, unstable")
        if cases == ("small_force",):
            linear = force / np.sqrt((k - m * grid ** 2) ** 2 + (c * grid) ** 2)
            ax.plot(grid, linear, color="black", lw=1, ls="--",
                    label="linear: A / √((k − m w²)² + (c w)²)")
        for case in cases:
            part = [r for r in rows if r["case"] == case]
            w, amp = column(part, "frequency"), column(part, "amplitude")
            style = {"up": ("tab:red", "^", "sweep up"), "down": ("tab:blue", "v", "sweep down"),
                     "small_force": ("tab:green", "o", "simulated")}[case]
            ax.plot(w, amp, marker=style[1], color=style[0], ms=4, lw=0.8, label=style[2])
            if case in ("up", "down"):
                # Mark the jump: the largest change of amplitude between neighbouring steps.
                i = int(np.argmax(np.abs(np.diff(amp))))
                low_w, high_w = sorted((w[i], w[i + 1]))
                ax.annotate(f"jump {'down' if case == 'up' else 'up'} between\n"
                            f"w = {low_w:.2f} and {high_w:.2f} rad/s",
                            xy=((w[i] + w[i + 1]) / 2, (amp[i] + amp[i + 1]) / 2),
                            xytext=(12, 0) if case == "up" else (-150, -70),
                            textcoords="offset points",
                            fontsize=8, color=style[0], va="center",
                            arrowprops={"arrowstyle": "->", "color": style[0]})
        ax.set_xlabel("forcing frequency w [rad/s]")
        ax.set_ylabel("steady-state amplitude [m]")
        ax.set_title(f"A = {force:g} N" + (": jump phenomenon" if force > 0.1 else ": linear regime"))
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"Duffing (A.5) frequency response, m = {m:g} kg, c = {c:g} N s/m, k = {k:g} N/m, "
                 f"a = {a:g} 1/m", fontsize=11)
    fig.tight_layout()
    fig.savefig(figures / "duffing_hysteresis.png", dpi=DPI)
    plt.close(fig)


FIGURES += [cart_pole_free, cart_pole_lqr, integrator_comparison, duffing]


def stick_slip(data, figures):
    free_path, driven_path = data / "stick_slip_free.csv", data / "stick_slip_driven.csv"
    if not (free_path.exists() and driven_path.exists()):
        return
    fig, axes = plt.subplots(2, 1, figsize=(9, 7.5))

    def shade_stuck(ax, rows):
        t = column(rows, "t")
        stuck = np.array([r["mode"] == "stuck" for r in rows])
        start = None
        for i, s in enumerate(stuck):
            if s and start is None:
                start = t[i]
            if (not s or i == len(stuck) - 1) and start is not None:
                ax.axvspan(start, t[i], color="0.85", lw=0,
                           label="stuck (hybrid)" if not ax.get_legend_handles_labels()[1].count("stuck (hybrid)") else None)
                start = None

    free = read(free_path)
    hybrid = [r for r in free if r["case"] == "hybrid"]
    smooth = [r for r in free if r["case"] == "regularized"]
    ax = axes[0]
    shade_stuck(ax, hybrid)
    ax.plot(column(hybrid, "t"), column(hybrid, "y"), color="tab:blue", lw=1.6, label="hybrid (exact stick)")
    ax.plot(column(smooth, "t"), column(smooth, "y"), color="tab:orange", lw=1.0, ls="--",
            label="regularised tanh(v / 0.01)")
    ax.axhspan(-0.15 * 9.81, 0.15 * 9.81, color="tab:green", alpha=0.08, label="static band |k y| ≤ μs m g")
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("displacement y [m]")
    ax.set_title("Free vibration with static + Coulomb friction, Khalil (A.6): linear decay, then stick")
    ax.legend(fontsize=8, loc="upper right")

    driven = read(driven_path)
    hybrid = [r for r in driven if r["case"] == "hybrid"]
    smooth = [r for r in driven if r["case"] == "regularized"]
    ax = axes[1]
    shade_stuck(ax, hybrid)
    ax.plot(column(hybrid, "t"), column(hybrid, "v"), color="tab:blue", lw=1.4, label="velocity, hybrid")
    ax.plot(column(smooth, "t"), column(smooth, "v"), color="tab:orange", lw=0.9, ls="--",
            label="velocity, regularised")
    ax2 = ax.twinx()
    ax2.plot(column(hybrid, "t"), column(hybrid, "u"), color="0.4", lw=0.8, ls=":")
    ax2.set_ylabel("force u = 4 cos(0.5 t) [N] (dotted)")
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("velocity y' [m/s]")
    ax.set_title("Stribeck friction driven by a sinusoidal force: stick-slip limit cycle")
    ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    fig.savefig(figures / "stick_slip.png", dpi=DPI)
    plt.close(fig)


FIGURES += [stick_slip]


def double_pendulum(data, figures):
    paths = [data / f"double_pendulum_{n}.csv" for n in ("run", "trajectory", "flip", "modes")]
    if not all(p.exists() for p in paths):
        return
    run = read(paths[0])[0]
    l1, l2 = float(run["l1"]), float(run["l2"])
    rows = read(paths[1])
    methods = list(dict.fromkeys(r["method"] for r in rows))
    colors = dict(zip(methods, ("black", "tab:blue", "tab:orange", "tab:green")))
    flip = {r["method"]: r for r in read(paths[2])}
    fig = plt.figure(figsize=(12, 7.5))
    grid = fig.add_gridspec(2, 2, width_ratios=(1, 1.6))
    ax_path = fig.add_subplot(grid[:, 0])
    reference = [r for r in rows if r["method"] == methods[0]]
    th1, th2 = column(reference, "theta1"), column(reference, "theta2")
    x2 = l1 * np.sin(th1) + l2 * np.sin(th2)
    y2 = -l1 * np.cos(th1) - l2 * np.cos(th2)
    ax_path.plot(x2, y2, color="tab:purple", lw=0.5, alpha=0.8, label="second bob (reference)")
    ax_path.plot([0, l1 * np.sin(th1[0]), x2[0]], [0, -l1 * np.cos(th1[0]), y2[0]], "o-",
                 color="black", lw=2, ms=6, label="release")
    ax_path.set_aspect("equal")
    ax_path.set_xlabel("x [m]")
    ax_path.set_ylabel("y [m]")
    ax_path.set_title("Path of the second mass, 20 s")
    ax_path.legend(fontsize=8, loc="lower left")
    ax_angle = fig.add_subplot(grid[0, 1])
    ax_energy = fig.add_subplot(grid[1, 1])
    for method in methods:
        part = [r for r in rows if r["method"] == method]
        t = column(part, "t")
        ax_angle.plot(t, column(part, "theta2"), color=colors[method], lw=0.9, label=method)
        energy = column(part, "energy")
        ax_energy.semilogy(t[1:], np.abs(energy[1:] - energy[0]) + 1e-16, color=colors[method],
                           lw=0.8, label=method)
    if methods[0] in flip:
        t_flip = float(flip[methods[0]]["t"])
        ax_angle.axvline(t_flip, color="crimson", ls="--", lw=0.8,
                         label=f"first flip of rod 2, t = {t_flip:.4f} s")
    for level in (np.pi, -np.pi):
        ax_angle.axhline(level, color="0.6", lw=0.6, ls=":")
    ax_angle.set_ylabel("θ2 [rad]")
    ax_angle.set_title("Chaos: the methods agree for a few seconds, then part ways")
    ax_angle.legend(fontsize=8, loc="upper left")
    ax_energy.set_xlabel("time t [s]")
    ax_energy.set_ylabel("|E − E0| [J]")
    ax_energy.set_title("Energy error: RK4 and Stormer-Verlet dt = 1e-3, Rodas4 1e-9, DOP853 1e-12")
    ax_energy.legend(fontsize=8, loc="lower right")
    modes = read(paths[3])
    text = ", ".join(f"{m['mode']} ω = {float(m['omega_linearized']):.4f} rad/s" for m in modes)
    fig.suptitle(f"Double pendulum written on nldyn::ModelBase (autodiff Jacobians); "
                 f"small oscillations from linearize: {text}", fontsize=10)
    fig.tight_layout()
    fig.savefig(figures / "double_pendulum.png", dpi=DPI)
    plt.close(fig)


FIGURES += [double_pendulum]


def cart_pole_swing_up(data, figures):
    series, costs = data / "cart_pole_swing_up.csv", data / "cart_pole_swing_up_cost.csv"
    if not (series.exists() and costs.exists()):
        return
    rows = read(series)
    t = column(rows, "t")
    swing = np.array([r["phase"] == "swing_up" for r in rows])
    t_switch = t[swing].max()
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.0))
    ax = axes[0]
    ax.plot(t, column(rows, "theta"), label="pole angle θ [rad]")
    ax.plot(t, column(rows, "theta_dot"), lw=0.9, label="θ' [rad/s]")
    ax.plot(t, column(rows, "y"), label="cart position y [m]")
    ax.axvline(t_switch, color="0.4", ls=":", lw=0.9, label="iLQR → discrete LQR")
    ax.set_xlabel("time t [s]")
    ax.set_title("Swing-up from hanging (θ = π) and hold")
    ax.legend(fontsize=8, loc="upper right")
    ax.grid(alpha=0.3)
    ax = axes[1]
    ax.plot(t, column(rows, "force"), color="tab:red")
    for bound in (20, -20):
        ax.axhline(bound, color="0.5", ls="--", lw=0.8)
    ax.axvline(t_switch, color="0.4", ls=":", lw=0.9)
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("cart force F [N]")
    ax.set_title("Force, bounded |F| ≤ 20 N (F = 20 tanh v)")
    ax.grid(alpha=0.3)
    ax = axes[2]
    history = read(costs)
    ax.semilogy(column(history, "iteration"), column(history, "cost"), marker="o", ms=2)
    ax.set_xlabel("iLQR iteration")
    ax.set_ylabel("cost")
    ax.set_title("iLQR on the exact RK4 step Jacobians")
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(figures / "cart_pole_swing_up.png", dpi=DPI)
    plt.close(fig)


FIGURES += [cart_pole_swing_up]


def pendulum_ekf(data, figures):
    path = data / "pendulum_ekf.csv"
    if not path.exists():
        return
    rows = read(path)
    t = column(rows, "t")
    fig, axes = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    for ax, true, estimate, sigma, label in (
            (axes[0], "theta", "estimated_theta", "sigma_theta", "θ [rad]"),
            (axes[1], "theta_dot", "estimated_theta_dot", "sigma_theta_dot", "θ' [rad/s]")):
        if true == "theta":
            ax.plot(t, column(rows, "measured_theta"), ".", ms=1.5, color="0.6",
                    label="measured angle (σ = 0.05 rad)")
        x, s = column(rows, estimate), column(rows, sigma)
        ax.plot(t, column(rows, true), color="k", lw=1.0, label="truth")
        ax.plot(t, x, color="tab:blue", lw=1.0, label="EKF estimate")
        ax.fill_between(t, x - 3 * s, x + 3 * s, color="tab:blue", alpha=0.2, label="± 3σ")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="upper right", ncol=4)
    axes[0].set_title("Extended Kalman filter on the pendulum: A_k from the RK4 step's exact "
                      "Jacobian, angle measured only")
    axes[1].set_xlabel("time t [s]")
    fig.tight_layout()
    fig.savefig(figures / "pendulum_ekf.png", dpi=DPI)
    plt.close(fig)


FIGURES += [pendulum_ekf]


def parameter_identification(data, figures):
    paths = [data / f"parameter_identification_{n}.csv" for n in ("data", "convergence",
                                                                   "estimates")]
    if not all(p.exists() for p in paths):
        return
    rows, history, estimates = (read(p) for p in paths)
    cases = [("pendulum", "pendulum angle θ [rad]"),
             ("stribeck_mass_spring", "Stribeck mass-spring position y [m]")]
    fig, axes = plt.subplots(2, 2, figsize=(13, 7), gridspec_kw={"width_ratios": [2.2, 1]})
    for row, (case, label) in enumerate(cases):
        part = [r for r in rows if r["case"] == case]
        t = column(part, "t")
        ax = axes[row][0]
        ax.plot(t, column(part, "measured"), ".", ms=2, color="0.55", label="noisy data")
        ax.plot(t, column(part, "initial"), color="tab:orange", lw=0.9, ls="--",
                label="initial guess")
        ax.plot(t, column(part, "fitted"), color="tab:blue", lw=1.2, label="fit")
        text = "\n".join(f"{e['parameter']}: {float(e['estimate']):.4g} ± "
                         f"{float(e['standard_error']):.2g} (true {float(e['true']):g})"
                         for e in estimates if e["case"] == case)
        ax.text(0.99, 0.03, text, transform=ax.transAxes, ha="right", va="bottom", fontsize=8,
                bbox={"facecolor": "white", "alpha": 0.8, "edgecolor": "0.8"})
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="upper right")
        ax = axes[row][1]
        steps = [h for h in history if h["case"] == case]
        ax.semilogy(column(steps, "iteration"), column(steps, "cost"), marker="o", ms=3)
        ax.set_ylabel("sum of squared residuals")
        ax.grid(alpha=0.3, which="both")
    axes[0][0].set_title("Levenberg-Marquardt with exact trajectory sensitivities S_p")
    axes[0][1].set_title("convergence")
    axes[1][0].set_xlabel("time t [s]")
    axes[1][1].set_xlabel("accepted iteration")
    fig.tight_layout()
    fig.savefig(figures / "parameter_identification.png", dpi=DPI)
    plt.close(fig)


FIGURES += [parameter_identification]


def cart_pole_basin(data, figures):
    path = data / "cart_pole_basin.csv"
    if not path.exists():
        return
    rows = read(path)
    theta, omega = column(rows, "theta0"), column(rows, "omega0")
    n = int(round(np.sqrt(len(rows))))
    stabilised = np.array([int(r["stabilised"]) for r in rows]).reshape(n, n)
    steps = column(rows, "accepted_steps").reshape(n, n)
    extent = [theta.min(), theta.max(), omega.min(), omega.max()]
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.8), sharey=True)
    axes[0].imshow(stabilised, origin="lower", extent=extent, aspect="auto", cmap="Blues",
                   vmin=-0.3, vmax=1.2, interpolation="nearest")
    axes[0].set_title(f"LQR basin of attraction, |F| <= 10 N ({n} x {n} ensemble members)")
    axes[0].set_ylabel("initial tilt rate omega0 [rad/s]")
    image = axes[1].imshow(steps, origin="lower", extent=extent, aspect="auto", cmap="viridis",
                           interpolation="nearest")
    fig.colorbar(image, ax=axes[1], label="accepted Dormand-Prince steps")
    axes[1].set_title("work per member (until settled horizon or fall)")
    for ax in axes:
        ax.set_xlabel("initial tilt theta0 [rad] (cart at rest)")
        ax.plot([0], [0], "r+", ms=10)
    fig.tight_layout()
    fig.savefig(figures / "cart_pole_basin.png", dpi=DPI)
    plt.close(fig)


def duffing_bifurcation(data, figures, stem="duffing_bifurcation", how="ensemble members"):
    samples, periods = data / f"{stem}.csv", data / f"{stem}_period.csv"
    if not (samples.exists() and periods.exists()):
        return
    rows = read(samples)
    info = read(periods)
    m, c, k, a, w = (float(info[0][name])
                     for name in ("mass", "damping", "stiffness", "nonlinearity", "frequency"))
    fig, ax = plt.subplots(figsize=(12, 5.2))
    ax.plot(column(rows, "amplitude"), column(rows, "y"), ".", ms=1.2, color="tab:blue",
            alpha=0.6, label="Poincaré samples (from rest, after the transient)")
    small = np.linspace(0.02, 0.45, 60)
    # Harmonic balance, y = Y cos(w t - phi): at phase 0 the section shows Y cos(phi); its
    # envelope +-Y bounds the period-1 branch.
    envelope = np.array([duffing_response_curve(m, c, k, a, f, w)[0] for f in small])
    ax.plot(small, envelope, "--", color="crimson", lw=0.9, label="harmonic balance ±Y (small A)")
    ax.plot(small, -envelope, "--", color="crimson", lw=0.9)
    ax.set_xlabel("forcing amplitude A [N]")
    ax.set_ylabel("y at t = 2πn/w [m]")
    ax.set_title(f"Duffing bifurcation diagram: y'' + {c:g}y' + {k:g}y + {k * a * a:g}y³ = "
                 f"A cos({w:g}t), {len(info)} {how}")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    fig.savefig(figures / f"{stem}.png", dpi=DPI)
    plt.close(fig)


def duffing_bifurcation_mpi(data, figures):
    duffing_bifurcation(data, figures, "duffing_bifurcation_mpi", "amplitudes over MPI ranks")


def cart_pole_basin_mpi(data, figures):
    paths = [data / "cart_pole_basin_mpi.csv", data / "cart_pole_basin_mpi_unlimited.csv"]
    if not all(p.exists() for p in paths):
        return
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.8), sharey=True)
    for ax, path, title in zip(axes, paths, ["|F| <= 10 N", "no force limit"]):
        rows = read(path)
        theta, omega = column(rows, "theta0"), column(rows, "omega0")
        n = int(round(np.sqrt(len(rows))))
        stabilised = np.array([int(r["stabilised"]) for r in rows]).reshape(n, n)
        extent = [theta.min(), theta.max(), omega.min(), omega.max()]
        ax.imshow(stabilised, origin="lower", extent=extent, aspect="auto", cmap="Blues",
                  vmin=-0.3, vmax=1.2, interpolation="nearest")
        ax.set_title(f"LQR basin, {title}: {100 * stabilised.mean():.1f}% stabilised "
                     f"({n} x {n})", fontsize=10)
        ax.set_xlabel("initial tilt theta0 [rad] (cart at rest)")
        ax.plot([0], [0], "r+", ms=10)
    axes[0].set_ylabel("initial tilt rate omega0 [rad/s]")
    fig.suptitle("Cart-pole LQR basins of attraction, one MPI sweep of "
                 f"{2 * n * n} members", fontsize=11)
    fig.tight_layout()
    fig.savefig(figures / "cart_pole_basin_mpi.png", dpi=DPI)
    plt.close(fig)


FIGURES += [cart_pole_basin, duffing_bifurcation, cart_pole_basin_mpi, duffing_bifurcation_mpi]

if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: plot.py <example-output-directory> <figure-directory>")
    data, out = Path(sys.argv[1]), Path(sys.argv[2])
    out.mkdir(parents=True, exist_ok=True)
    for draw in FIGURES:
        draw(data, out)
    print(f"figures written to {out}")
