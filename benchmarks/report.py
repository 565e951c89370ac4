#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Tables of medians and ratios from the Google Benchmark JSON files that run.sh writes.

    report.py RESULTS_DIR      (fixed_step.json, model_evaluation.json, adaptive.json,
                                sensitivity.json, ...; a program run in rounds as
                                PROGRAM.r1.json, PROGRAM.r2.json, ...)

Times are the median CPU time over the repetitions, of every round (CPU time rather than
wall time, since the machine may be shared). Prints Markdown tables, and every target of
issues 8 and 24 with its measured ratio and whether it is met. The fixed-step and adaptive
programs' many-methods builds (fixed_step_many_methods, adaptive_many_methods) are reported
beside them, with the ratio many-methods / own unit.
"""
import glob
import json
import math
import os
import re
import statistics
import sys


def load(directory, program):
    """The runs of one program: run name -> its counters, with "ns" the median CPU time over
    every repetition found in PROGRAM.json and in PROGRAM.rK.json (run.sh's rounds, which
    alternate a program with its many-methods build)."""
    paths = [os.path.join(directory, program + ".json")]
    paths += sorted(glob.glob(os.path.join(glob.escape(directory), program + ".r*.json")))
    scale = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}
    runs = {}
    times = {}
    for path in paths:
        # A program none of whose benchmarks matched run.sh's --filter leaves no file or an
        # empty one: nothing to report for it.
        if not os.path.exists(path) or os.path.getsize(path) == 0:
            continue
        with open(path) as f:
            data = json.load(f)
        for b in data["benchmarks"]:
            name = b["run_name"]
            if b.get("error_occurred"):
                runs[name] = {"error": b.get("error_message", "error")}
                continue
            # The repetitions themselves; the medians are taken here, over all rounds.
            if b.get("run_type") == "aggregate":
                continue
            runs.setdefault(name, {k: v for k, v in b.items() if isinstance(v, (int, float))})
            times.setdefault(name, []).append(b["cpu_time"] * scale[b["time_unit"]])
    for name, values in times.items():
        runs[name]["ns"] = statistics.median(values)
        runs[name]["repetitions"] = len(values)
    return runs


def fmt(value, digits=3):
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "n/a"
    if isinstance(value, float) and (abs(value) >= 1e5 or (0 < abs(value) < 1e-2)):
        return f"{value:.2e}"
    return f"{value:.{digits}g}"


targets = []


def target(description, ratio, limit, at_most=True):
    if ratio is None:
        targets.append((description, "n/a", f"{'<=' if at_most else '>='} {limit}", "not measured"))
        return
    met = ratio <= limit if at_most else ratio >= limit
    targets.append((description, fmt(ratio), f"{'<=' if at_most else '>='} {limit}",
                    "met" if met else "MISSED"))


FIXED_STEP_VARIANTS = ("nldyn", "nldyn_stepper", "nldyn_per_dt", "plain_scalar", "plain",
                       "eigenloop", "odeint_rk4", "odeint_rk4classic")


def fixed_step_rows(runs, model):
    rows = {}
    for name, r in runs.items():
        m = re.match(rf"BM_Rk4{model}_(\w+)$", name)
        if m and "ns" in r:
            rows[m.group(1)] = r["ns"] / r["steps"]
    return rows


def fixed_step_table(runs, title):
    """One unit's table: ns/step, and ratios to the fastest plain loop (the scalar build or
    the unit's own, whichever is faster) and to odeint's faster stepper."""
    print(f"### {title}\n")
    print("| model | variant | ns/step | / fastest plain | / odeint best |")
    print("|---|---|---|---|---|")
    for model in ("Pendulum", "CartPole"):
        rows = fixed_step_rows(runs, model)
        if not rows:
            continue
        plain = min((v for k, v in rows.items() if k.startswith("plain")), default=None)
        best = min((v for k, v in rows.items() if k.startswith("odeint")), default=None)
        order = {v: i for i, v in enumerate(FIXED_STEP_VARIANTS)}
        for variant in sorted(rows, key=lambda k: (order.get(k, len(order)), k)):
            v = rows[variant]
            print(f"| {model} | {variant} | {fmt(v)} | {fmt(v / plain) if plain else 'n/a'} | "
                  f"{fmt(v / best) if best else 'n/a'} |")
    print()


def fixed_step(own, many):
    if not own and not many:
        return
    print("## Fixed-step RK4, 10^6 steps of dt = 1e-3 (ns/step)\n")
    print("`plain_scalar` is the plain loop compiled without auto-vectorisation "
          "(plain_scalar_rk4.cpp), `plain` the same loop compiled in the benchmark's unit; "
          "\"fastest plain\" is the faster of the two.\n")
    if own:
        fixed_step_table(own, "In a unit of their own (nldyn_fixed_step_benchmark)")
    if many:
        fixed_step_table(many, "In the many-methods unit (nldyn_fixed_step_benchmark_many_methods)")
    if own and many:
        print("### Many-methods unit / own unit, same run\n")
        print("| model | variant | own unit ns/step | many-methods ns/step | many / own |")
        print("|---|---|---|---|---|")
        for model in ("Pendulum", "CartPole"):
            a, b = fixed_step_rows(own, model), fixed_step_rows(many, model)
            for variant in FIXED_STEP_VARIANTS:
                if variant in a and variant in b:
                    print(f"| {model} | {variant} | {fmt(a[variant])} | {fmt(b[variant])} | "
                          f"{fmt(b[variant] / a[variant])} |")
        print()
    for model in ("Pendulum", "CartPole"):
        # Issue 8's rows, in the unit of its own.
        rows = fixed_step_rows(own, model)
        plain = min((v for k, v in rows.items() if k.startswith("plain")), default=None)
        best = min((v for k, v in rows.items() if k.startswith("odeint")), default=None)
        nldyn = rows.get("nldyn")
        target(f"RK4 {model}: nldyn / fastest plain loop (own unit)",
               nldyn / plain if nldyn and plain else None, 1.10)
        target(f"RK4 {model}: nldyn / odeint best (own unit)",
               nldyn / best if nldyn and best else None, 1.0)
    for model in ("Pendulum", "CartPole"):
        # Issue 24's rows, in the many-methods unit.
        rows = fixed_step_rows(many, model)
        plain = min((v for k, v in rows.items() if k.startswith("plain")), default=None)
        for variant, label, limit in (("nldyn", "integrate, whole run", 1.05),
                                      ("nldyn_stepper", "ClosedLoopStepper", 1.02),
                                      ("nldyn_per_dt", "one integrate per dt", 1.3)):
            v = rows.get(variant)
            target(f"RK4 {model}: {label} / fastest plain loop (many-methods unit)",
                   v / plain if v and plain else None, limit)


def model_evaluation(runs):
    if not runs:
        return
    print("## Model evaluation (ns/evaluation)\n")
    print("| model | evaluation | ns | / f | central differences / analytic | AutoDiff / analytic |")
    print("|---|---|---|---|---|---|")
    models = sorted({re.match(r"BM_Eval(\w+?)_", n).group(1) for n in runs if n.startswith("BM_Eval")})
    for model in models:
        rows = {}
        for name, r in runs.items():
            m = re.match(rf"BM_Eval{model}_(\w+)$", name)
            if m and "ns" in r:
                rows[m.group(1)] = r["ns"] / r["evaluations"]
        analytic = rows.get("jacobian_x")
        f = rows.get("f")
        for case in ("f", "plain_f", "jacobian_x", "plain_jacobian_x", "jacobian_u",
                     "f_and_jacobians", "central_difference_x", "autodiff_x"):
            if case not in rows:
                continue
            v = rows[case]
            per_f = fmt(v / f) if f and case in ("jacobian_x", "jacobian_u", "f_and_jacobians") else ""
            cd = fmt(v / analytic) if case == "central_difference_x" and analytic else ""
            ad = fmt(v / analytic) if case == "autodiff_x" and analytic else ""
            print(f"| {model} | {case} | {fmt(v)} | {per_f} | {cd} | {ad} |")
        # Issue 24's revised rows: the analytic Jacobians against f itself.
        if f and analytic:
            target(f"{model}: jacobian_x / f", analytic / f, 1.3)
        if f and "f_and_jacobians" in rows:
            target(f"{model}: f_and_jacobians / f", rows["f_and_jacobians"] / f, 1.6)
        if analytic and "autodiff_x" in rows:
            target(f"{model}: AutoDiffScalar / analytic jacobian_x",
                   rows["autodiff_x"] / analytic, 3.0, at_most=False)
    print()


def adaptive_table(runs):
    table = {}
    for name, r in runs.items():
        m = re.match(r"BM_Adaptive_(nldyn|odeint)<(?:nldyn::)?(\w+)>/(\d+)$", name)
        if m and "ns" in r:
            table.setdefault(m.group(2), {})[int(m.group(3))] = r
    return table


def tol_name(argument):
    # The benchmark argument is four times the number of decades: tol = 10^(-argument / 4).
    return f"1e-{argument // 4}" if argument % 4 == 0 else f"10^-{argument / 4:g}"


# The error levels of the equal-error comparison: quarter decades 1e-3 ... 1e-12.
LEVELS = [(3 + k / 4, 10.0 ** -(3 + k / 4)) for k in range(37)]


def level_name(exponent):
    return f"1e-{exponent:.0f}" if exponent == int(exponent) else f"10^-{exponent:g}"


def envelope(rows):
    """The monotone lower envelope of one method's work-precision points (error, time): the
    runs that no run with a smaller or equal error beats in time, ordered by error; their
    times fall as the error grows. At 100 periods the error is mostly phase and not monotone
    in the tolerance, so some runs (a tighter tolerance that happened to land on a larger
    error, or a looser one that cost more) lie above the envelope and are left out."""
    points = sorted((r["error"], r["ns"] / 1e3) for r in rows.values() if r["error"] > 0)
    front = []
    for error, time in points:
        if not front or time < front[-1][1]:
            if front and error == front[-1][0]:
                front[-1] = (error, time)
            else:
                front.append((error, time))
    return front, len(points)


def time_at(front, level):
    """The time (us) to reach `level`, interpolated linearly in log(time) against log(error)
    between the envelope's neighbouring points; None outside the errors the envelope covers."""
    if not front or level < front[0][0] or level > front[-1][0]:
        return None
    for (e0, t0), (e1, t1) in zip(front, front[1:]):
        if e0 <= level <= e1:
            w = (math.log(level) - math.log(e0)) / (math.log(e1) - math.log(e0))
            return math.exp(math.log(t0) + w * (math.log(t1) - math.log(t0)))
    return front[0][1]  # a one-point envelope at exactly this level


def equal_error(table, unit, with_targets):
    """DP54 against dopri5 and the best nldyn method against odeint's best, at equal achieved
    error (issue 24's revised rows)."""
    fronts = {method: envelope(rows) for method, rows in table.items()}
    print(f"### At equal achieved error, {unit}\n")
    print("Each method's time at an error level is interpolated on its work-precision curve "
          "(log time against log error, piecewise linear) between the runs of its monotone "
          "envelope, only within the errors that envelope covers.\n")
    print("| method | runs | on the envelope | errors covered |")
    print("|---|---|---|---|")
    for method in sorted(fronts):
        front, count = fronts[method]
        if front:
            print(f"| {method} | {count} | {len(front)} | {fmt(front[0][0])} ... "
                  f"{fmt(front[-1][0])} |")
    print()
    print("| error | DP54 (us) | dopri5 (us) | DP54 / dopri5 | best nldyn (us) | best odeint (us) "
          "| best nldyn / best odeint |")
    print("|---|---|---|---|---|---|---|")
    worst_dp = worst_best = None
    for exponent, level in LEVELS:
        times = {m: time_at(f, level) for m, (f, _) in fronts.items()}
        dp, od = times.get("DormandPrince54"), times.get("OdeintDopri5")
        ours = [(t, m) for m, t in times.items() if t is not None and not m.startswith("Odeint")]
        theirs = [(t, m) for m, t in times.items() if t is not None and m.startswith("Odeint")]
        dp_ratio = dp / od if dp and od else None
        best_ratio = min(ours)[0] / min(theirs)[0] if ours and theirs else None
        if dp_ratio is not None and (worst_dp is None or dp_ratio > worst_dp[0]):
            worst_dp = (dp_ratio, exponent)
        if best_ratio is not None and (worst_best is None or best_ratio > worst_best[0]):
            worst_best = (best_ratio, exponent)
        if dp is None and od is None and not ours and not theirs:
            continue  # a level no method's envelope covers
        best_ours = f"{fmt(min(ours)[0])} ({min(ours)[1]})" if ours else "n/a"
        best_theirs = f"{fmt(min(theirs)[0])} ({min(theirs)[1]})" if theirs else "n/a"
        print(f"| {level_name(exponent)} | {fmt(dp)} | {fmt(od)} | {fmt(dp_ratio)} | {best_ours} "
              f"| {best_theirs} | {fmt(best_ratio)} |")
    print()
    if with_targets:
        target("DP54 / dopri5 time at equal achieved error, worst level"
               + (f" ({level_name(worst_dp[1])})" if worst_dp else ""),
               worst_dp[0] if worst_dp else None, 0.9)
        target("best nldyn / best odeint time at equal achieved error, worst level"
               + (f" ({level_name(worst_best[1])})" if worst_best else ""),
               worst_best[0] if worst_best else None, 0.6)


def adaptive_units(own_table, many_table):
    """Each nldyn method's time in the many-methods unit against its time in a unit of its
    own, over its tolerances (same run)."""
    print("### Many-methods unit / own unit, same run\n")
    print("| method | tolerances | median many / own | min | max |")
    print("|---|---|---|---|---|")
    worst = None
    for method in sorted(set(own_table) & set(many_table)):
        ratios = [many_table[method][e]["ns"] / own_table[method][e]["ns"]
                  for e in sorted(set(own_table[method]) & set(many_table[method]))]
        if not ratios:
            continue
        median = statistics.median(ratios)
        print(f"| {method} | {len(ratios)} | {fmt(median)} | {fmt(min(ratios))} | "
              f"{fmt(max(ratios))} |")
        if not method.startswith("Odeint") and (worst is None or median > worst[0]):
            worst = (median, method)
    print()
    target("adaptive: many-methods / own unit time, worst method's median over tolerances"
           + (f" ({worst[1]})" if worst else ""), worst[0] if worst else None, 1.05)


def adaptive(own, many):
    own_table, many_table = adaptive_table(own), adaptive_table(many)
    if not own_table and not many_table:
        return
    print("## Adaptive work-precision, pendulum theta0 = 2.5, t in [0, 1000]\n")
    if own_table:
        adaptive_data(own_table, "unit of its own")
    if own_table and many_table:
        adaptive_units(own_table, many_table)
    if own_table:
        equal_error(own_table, "unit of its own", with_targets=not many_table)
    if many_table:
        equal_error(many_table, "many-methods unit", with_targets=True)


def adaptive_data(table, unit):
    print(f"### Runs, {unit}\n")
    print("| method | tol | RHS evals | accepted | rejected | error at t=1000 | time (us) |")
    print("|---|---|---|---|---|---|---|")
    for method in sorted(table):
        for exponent in sorted(table[method]):
            r = table[method][exponent]
            print(f"| {method} | {tol_name(exponent)} | {int(r['rhs_evaluations'])} | "
                  f"{int(r['accepted_steps'])} | {int(r['rejected_steps'])} | {fmt(r['error'])} | "
                  f"{fmt(r['ns'] / 1e3)} |")
    print()
    dp, od = table.get("DormandPrince54"), table.get("OdeintDopri5")
    if dp and od:
        print(f"### DormandPrince54 vs odeint dopri5 at equal tolerance, {unit}\n")
        print("| tol | RHS evals ratio | error ratio | time ratio |")
        print("|---|---|---|---|")
        worst = {"rhs": 0.0, "error": 0.0, "time": 0.0}
        # At the decades 1e-3 ... 1e-13, the tolerances issue 8 states the target at.
        for exponent in sorted(e for e in set(dp) & set(od) if e % 4 == 0):
            a, b = dp[exponent], od[exponent]
            rhs = a["rhs_evaluations"] / b["rhs_evaluations"]
            err = a["error"] / b["error"] if b["error"] > 0 else float("nan")
            time = a["ns"] / b["ns"]
            worst["rhs"] = max(worst["rhs"], rhs)
            worst["error"] = max(worst["error"], err)
            worst["time"] = max(worst["time"], time)
            print(f"| {tol_name(exponent)} | {fmt(rhs)} | {fmt(err)} | {fmt(time)} |")
        print()
        print(f"Worst tolerance: RHS evaluations {fmt(worst['rhs'])}, error {fmt(worst['error'])}, "
              f"time {fmt(worst['time'])} (issue 8's rows, replaced by the equal-error rows).\n")
    # Work-precision: the fastest run of each library that reaches each error level.
    levels = [10.0 ** -e for e in range(2, 11)]
    print(f"### Best time to reach an error level (us), {unit}\n")
    print("| error <= | best nldyn | best odeint | ratio |")
    print("|---|---|---|---|")
    worst = 0.0
    for level in levels:
        best = {}
        for method, rows in table.items():
            library = "odeint" if method.startswith("Odeint") else "nldyn"
            for exponent, r in rows.items():
                if r["error"] <= level:
                    t = r["ns"] / 1e3
                    if library not in best or t < best[library][0]:
                        best[library] = (t, f"{method} {tol_name(exponent)}")
        if "nldyn" in best and "odeint" in best:
            ratio = best["nldyn"][0] / best["odeint"][0]
            worst = max(worst, ratio)
            print(f"| {level:.0e} | {fmt(best['nldyn'][0])} ({best['nldyn'][1]}) | "
                  f"{fmt(best['odeint'][0])} ({best['odeint'][1]}) | {fmt(ratio)} |")
    print()
    print(f"Worst level: {fmt(worst)} (issue 8's row, replaced by the equal-error rows).\n")


def stiff(runs):
    if not runs:
        return
    print("## Stiff mass-spring (Rodas4 vs rosenbrock4 vs CVODE)\n")
    print("Errors: the largest absolute error over the 40 outputs against RadauIIA5 at rtol "
          "1e-13, atol 1e-15, in y, in y' and in both (max-norm).\n")
    print("| solver | time (us) | steps | RHS evals | Jacobians | error in y | error in y' "
          "| at t | max-norm error |")
    print("|---|---|---|---|---|---|---|---|---|")
    times = {}
    errors = {}
    for name, r in sorted(runs.items()):
        if "ns" not in r:
            continue
        solver = name.replace("BM_Stiff_", "")
        times[solver] = r["ns"] / 1e3
        errors[solver] = r["error"]
        print(f"| {solver} | {fmt(times[solver])} | {int(r['steps'])} | "
              f"{int(r['rhs_evaluations'])} | {int(r['jacobian_evaluations'])} | "
              f"{fmt(r.get('error_y'))} | {fmt(r.get('error_dy'))} | "
              f"{fmt(r.get('error_dy_time'))} | {fmt(r['error'])} |")
    print()
    for name, r in sorted(runs.items()):
        for gap, label in (("reference_gap_dop853", "DormandPrince853 at rtol 1e-13, atol 1e-15"),
                           ("reference_gap", "CVODE at rtol 1e-12, atol 1e-14")):
            if gap in r:
                print(f"- reference against {label}: largest difference {fmt(r[gap])}")
    print()
    ours = times.get("nldyn_rodas4")
    if ours and "odeint_rosenbrock4" in times:
        target("Rodas4 / odeint rosenbrock4 time", ours / times["odeint_rosenbrock4"], 1.0)
        target("Rodas4 / odeint rosenbrock4 error (max-norm over y, y')",
               errors["nldyn_rodas4"] / errors["odeint_rosenbrock4"], 1.0)
    if ours and "cvode_bdf" in times:
        target("Rodas4 / CVODE time", ours / times["cvode_bdf"], 0.3)
        target("Rodas4 / CVODE error (max-norm over y, y')",
               errors["nldyn_rodas4"] / errors["cvode_bdf"], 1.0)


def allocation(runs):
    if not runs:
        return
    print("## Heap allocations\n")
    print("| method | allocations per step | allocations in a whole integration |")
    print("|---|---|---|")
    worst = 0.0
    for name, r in sorted(runs.items()):
        method = re.sub(r"BM_Allocations<(?:nldyn::)?(\w+)>", r"\1", name)
        if "error" in r and "allocations" not in r:
            print(f"| {method} | allocated | {r['error']} |")
            worst = float("inf")
            continue
        worst = max(worst, r["allocations_per_step"], r["allocations"])
        print(f"| {method} | {fmt(r['allocations_per_step'])} | {int(r['allocations'])} |")
    print()
    target("heap allocations per step, every method", worst, 0.0)


def sensitivity(runs):
    """Forward sensitivities: each nldyn case against the fastest CVODES case of the same
    problem whose sensitivity error is at most the nldyn case's."""
    cases = {"nldyn": [], "cvodes": []}
    for name, r in runs.items():
        m = re.match(r"(\w+)/(nldyn|cvodes)/(.+)/tol:([0-9.e+-]+)$", name)
        if m and "ns" in r and "sens_error" in r:
            cases[m.group(2)].append((m.group(1), m.group(3), m.group(4), r))
    if not cases["nldyn"]:
        return
    print("## Forward sensitivities against CVODES, t in [0, 10], S = [dx/dx0 | dx/du] at t = 10\n")
    for name, r in sorted(runs.items()):
        if name.endswith("/Reference/iterations:1") or name.endswith("/Reference"):
            gaps = ", ".join(f"{k} = {fmt(r[k])}" for k in ("cvodes_sens_gap", "dp853_sens_gap")
                             if k in r)
            print(f"- {name.split('/')[0]} reference (Verner98, 1e-13): {gaps}")
    print()
    print("| problem | nldyn | tol | sens_error | steps | us | CVODES (fastest as accurate) | tol "
          "| sens_error | steps | us | ratio |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    worst = None
    for problem, label, tol, a in sorted(cases["nldyn"], key=lambda c: (c[0], c[1], -float(c[2]))):
        rivals = [c for c in cases["cvodes"]
                  if c[0] == problem and c[3]["sens_error"] <= a["sens_error"]]
        if not rivals:
            print(f"| {problem} | {label} | {tol} | {fmt(a['sens_error'])} | {int(a['steps'])} | "
                  f"{fmt(a['ns'] / 1e3)} | none as accurate | | | | | |")
            continue
        _, blabel, btol, b = min(rivals, key=lambda c: c[3]["ns"])
        ratio = a["ns"] / b["ns"]
        worst = ratio if worst is None else max(worst, ratio)
        print(f"| {problem} | {label} | {tol} | {fmt(a['sens_error'])} | {int(a['steps'])} | "
              f"{fmt(a['ns'] / 1e3)} | {blabel} | {btol} | {fmt(b['sens_error'])} | "
              f"{int(b['steps'])} | {fmt(b['ns'] / 1e3)} | {fmt(ratio)} |")
    print()
    target("sensitivities: nldyn / CVODES time at equal or better accuracy, worst case", worst, 0.5)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    directory = sys.argv[1]
    fixed_step(load(directory, "fixed_step"), load(directory, "fixed_step_many_methods"))
    model_evaluation(load(directory, "model_evaluation"))
    adaptive(load(directory, "adaptive"), load(directory, "adaptive_many_methods"))
    stiff(load(directory, "stiff"))
    allocation(load(directory, "allocation"))
    sensitivity(load(directory, "sensitivity"))
    print("## Targets\n")
    print("| target | measured | required | |")
    print("|---|---|---|---|")
    for row in targets:
        print("| " + " | ".join(row) + " |")


if __name__ == "__main__":
    main()
