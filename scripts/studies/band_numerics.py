#!/usr/bin/python3
"""Is the wide shear band of the steady shears numerical or the model's?

One 2,500-disk sample (seed 1, aggregated, densified at sigma* = 0.01), confined and sheared at one sigma*
with four solver settings, everything else equal:

  base   the studies' steady shears (scripts/studies/studies.py, protocol v1): shear step_fraction 0.002,
         TEST_SOLVER (tol 1e-5, tol_max 1e-3, max_iter 3000, extrapolate 200); cemented: contact.rupture =
         plastic (STEADY_CONTACT); cohesionless: COH_STEADY_SOLVER (warm_start 0.9)
  dt2    base with half the time step (step_fraction 0.001)
  tight  base with tol 1e-6, tol_max 1e-4 (about 10x smaller true velocity error)
  loose  LMGC90-style: tol 1.666e-4 (quadratic mean), tol_max 1e6 (never binds), check_every 50, extrapolate 0
  base_long  base sheared further (its rows repeat base's bit for bit up to base's gamma_max)

  band_numerics.py cases  [--work DIR] [--n N] [--seed S]   write the case files (DIR/cases)
  band_numerics.py run    [--work DIR] [NAME ...]      run what is missing, one cemcd at a time, nice 19
  band_numerics.py report [--work DIR] [--out DIR]     table (table.csv, table.md), figure, summaries

The runs write to DIR/runs/NAME (DIR: /tmp/band); the report reads their series.csv / profile.csv /
summary.json (a run stopped before its end: its series.csv.tmp / profile.csv.tmp, flagged "partial").
cemcd: $CEMCD, else DIR/cemcd.
"""
import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

# ------------------------------------------------------------------ the cases
N = 2500
SEED = 1
# The studies' own numbers and case writer (the runs are the studies' steady shears, varied one setting at a time).
sys.path.insert(0, str(Path(__file__).resolve().parent))
from studies import (CONSTRUCTION_SOLVER, COHESIONLESS_LAWS, D_MEAN, DENSITY, STRESS_SCALE,  # noqa: E402
                     TEST_SOLVER, to_toml)

VARIANTS = {
    "base": {"step_fraction": 0.002, "solver": {}},
    "base_long": {"step_fraction": 0.002, "solver": {}},  # base, sheared further (the same steps to base's end)
    "dt2": {"step_fraction": 0.001, "solver": {}},
    "tight": {"step_fraction": 0.002, "solver": {"tol": 1e-6, "tol_max": 1e-4}},
    "loose": {"step_fraction": 0.002, "solver": {"tol": 1.666e-4, "tol_max": 1e6, "check_every": 50,
                                                  "extrapolate": 0.0}},
}
# The shears: material, sigma*, and the gamma_max of each variant (set by the CPU time each could have).
SHEARS = {
    "cem_s0.02": {"material": "cem", "sigma": 0.02,
                  "gamma": {"base": 0.6, "dt2": 0.6, "tight": 0.3, "loose": 1.2, "base_long": 1.2}},
    "coh_s0.1": {"material": "coh", "sigma": 0.1,
                 "gamma": {"base": 0.3, "loose": 0.3}},
}
CHECKPOINT_EVERY = 2000  # steps


def confine_max_time(sigma):
    """studies.py _confine: about 3,000 steps of the confine stage's dt rule."""
    v_ref = math.sqrt(max(abs(sigma), 0.01) * STRESS_SCALE / DENSITY)
    return round(3000 * 0.05 * D_MEAN / v_ref, 4)


def cases():
    """name -> (case dict, header, [dependencies])"""
    out = {}
    for mat in ("cem", "coh"):
        laws = {k: dict(v) for k, v in COHESIONLESS_LAWS.items()} if mat == "coh" else {}
        agg = {"sample": {"n": N, "seed": SEED}, "solver": dict(CONSTRUCTION_SOLVER), **laws,
               "stage": [{"kind": "aggregate", "ke_ratio": 1e-3, "max_time": 200.0}],
               "output": {"checkpoint_every": 5000}}
        out[f"agg_{mat}"] = (agg, f"{N}-disk {mat} aggregate (studies.py, protocol v1, n = {N})", [])
        dens = {"sample": {"from": f"../runs/agg_{mat}"}, "solver": dict(CONSTRUCTION_SOLVER), **laws,
                "stage": [{"kind": "densify", "sigma_star": 0.01, "speed_tol": 0.01, "max_time": 100.0}],
                "output": {"checkpoint_every": 5000}}
        out[f"dens_{mat}_s0.01"] = (dens, f"{N}-disk {mat} sample densified at sigma* = 0.01", [f"agg_{mat}"])
    for shear, S in SHEARS.items():
        mat, s = S["material"], S["sigma"]
        laws = {k: dict(v) for k, v in COHESIONLESS_LAWS.items()} if mat == "coh" else {}
        for var, gmax in S["gamma"].items():
            V = VARIANTS[var]
            solver = dict(TEST_SOLVER)
            if mat == "coh":
                solver["warm_start"] = 0.9  # COH_STEADY_SOLVER
            solver.update(V["solver"])
            case = {"sample": {"from": f"../runs/dens_{mat}_s0.01"}, "solver": solver}
            if mat == "cem":
                case["contact"] = {"rupture": "plastic"}  # STEADY_CONTACT
            case.update(laws)
            case["stage"] = [
                {"kind": "confine", "sigma_star": s, "max_time": confine_max_time(s), "speed_tol": 0.01},
                {"kind": "shear", "sigma_star": s, "gamma_max": gmax, "step_fraction": V["step_fraction"]}]
            case["output"] = {"checkpoint_every": CHECKPOINT_EVERY}
            out[f"{shear}_{var}"] = (case, f"steady shear {shear}, variant {var} (band_numerics.py)",
                                     [f"dens_{mat}_s0.01"])
    return out


def write_cases(work):
    (work / "cases").mkdir(parents=True, exist_ok=True)
    for name, (case, header, _) in cases().items():
        (work / "cases" / f"{name}.toml").write_text(to_toml(case, header))


def cemcd(work):
    return os.environ.get("CEMCD", str(work / "cemcd"))


def run(work, names):
    write_cases(work)
    all_cases = cases()
    (work / "runs").mkdir(exist_ok=True)
    (work / "logs").mkdir(exist_ok=True)
    times_path = work / "timings.json"
    times = json.loads(times_path.read_text()) if times_path.exists() else {}
    for name in names or list(all_cases):
        out = work / "runs" / name
        if (out / "summary.json").exists():
            continue
        for dep in all_cases[name][2]:
            if not (work / "runs" / dep / "summary.json").exists():
                sys.exit(f"band_numerics: {name} needs {dep} first")
        args = ["nice", "-n", "19", cemcd(work), "run", f"../cases/{name}.toml", "--out", name]
        if (out / "checkpoint.bin").exists():
            args.append("--resume")
        t0, r0 = time.time(), os.times()
        with open(work / "logs" / f"{name}.log", "a") as log:
            rc = subprocess.call(args, cwd=work / "runs", stdout=log, stderr=subprocess.STDOUT)
        r1 = os.times()
        times[name] = {"wall_s": round(time.time() - t0, 1),
                       "cpu_s": round(r1.children_user - r0.children_user + r1.children_system - r0.children_system, 1),
                       "rc": rc}
        times_path.write_text(json.dumps(times, indent=1) + "\n")
        if rc != 0:
            sys.exit(f"band_numerics: {name}: cemcd exit {rc}")


# ------------------------------------------------------------------ the report
GAMMAS = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]   # where the table reads the runs
Q_WINDOW = 0.05                           # q*/p*, e, kappa: mean of the series rows in (gamma - 0.05, gamma]


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def run_files(rdir):
    """(series rows, profile rows, summary or None, partial?) of a run folder."""
    partial = not (rdir / "summary.json").exists()
    sfx = ".tmp" if partial else ""
    series = read_csv(rdir / f"series.csv{sfx}")
    prof = read_csv(rdir / f"profile.csv{sfx}") if (rdir / f"profile.csv{sfx}").exists() else []
    summary = None if partial else json.loads((rdir / "summary.json").read_text())
    return series, prof, summary, partial


def fnum(x):
    try:
        return float(x)
    except (TypeError, ValueError):
        return float("nan")


def profiles(prof_rows, shear_stage):
    """[(gamma, layers)], layers: list of dicts with floats, one profile per gamma, in order."""
    out = {}
    for r in prof_rows:
        if int(r["stage"]) != shear_stage:
            continue
        out.setdefault(r["gamma"], []).append({k: fnum(v) for k, v in r.items()})
    return sorted(((float(g), L) for g, L in out.items()), key=lambda t: t[0])


def band_of(y_edges, y_mid, u):
    """cemcd's find_band (standalone/src/analysis.cpp): the profile u(y) through the layer centres, pinned to 0
    at the bottom wall and 1 at the top; H = (y90 - y10) / 0.8 where it first reaches 0.1 and 0.9; capped at the
    height. Returns (H, y_lo, y_hi) in the units of y."""
    y = [y_edges[0]] + list(y_mid) + [y_edges[1]]
    v = [0.0] + list(u) + [1.0]

    def first_reach(level):
        for k in range(1, len(y)):
            if v[k] >= level:
                du = v[k] - v[k - 1]
                f = (level - v[k - 1]) / du if du > 0 else 1.0
                return y[k - 1] + min(max(f, 0.0), 1.0) * (y[k] - y[k - 1])
        return y[-1]

    y10 = first_reach(0.1)
    y90 = max(first_reach(0.9), y10)
    h = (y90 - y10) / 0.8
    mid = 0.5 * (y10 + y90)
    lo, hi = max(y_edges[0], mid - 0.5 * h), min(y_edges[1], mid + 0.5 * h)
    return min(h, y_edges[1] - y_edges[0]), lo, hi


def profile_arrays(L):
    ok = [l for l in L if l["n_disks"] > 0 and not math.isnan(l["x_over_xwall"])]
    y0, y1 = L[0]["y_lo"], L[-1]["y_hi"]
    return ok, y0, y1


def cumulative_band(gamma, L):
    ok, y0, y1 = profile_arrays(L)
    return band_of((y0, y1), [0.5 * (l["y_lo"] + l["y_hi"]) for l in ok], [l["x_over_xwall"] for l in ok])


def incremental(ga, La, gb, Lb):
    """The displacement profile of the strain between two profiles, (y/Y, du/dx_wall) at profile b's layers:
    each layer's mean displacement since the shear start at gamma_b minus that at gamma_a at the same
    relative height (interpolated), over the wall's displacement between them."""
    import numpy as np
    oka, ya0, ya1 = profile_arrays(La)
    okb, yb0, yb1 = profile_arrays(Lb)
    xwa, xwb = ga * (ya1 - ya0), gb * (yb1 - yb0)
    ra = np.array([l["y_over_ywall"] for l in oka])
    dxa = np.array([l["x_over_xwall"] for l in oka]) * xwa
    rb = np.array([l["y_over_ywall"] for l in okb])
    dxb = np.array([l["x_over_xwall"] for l in okb]) * xwb
    du = (dxb - np.interp(rb, ra, dxa)) / (xwb - xwa)
    return rb, du, (yb0, yb1), [0.5 * (l["y_lo"] + l["y_hi"]) for l in okb]


def kappa_in_out(L, lo, hi):
    """Bonded fraction of the contacts in [lo, hi] (layer overlap weights, as cemcd's slab_stats) and outside."""
    cin = bin_ = cout = bout = 0.0
    for l in L:
        h = l["y_hi"] - l["y_lo"]
        w = max(0.0, min(l["y_hi"], hi) - max(l["y_lo"], lo)) / h
        cin += w * l["n_contacts"]
        bin_ += w * l["n_bonded"]
        cout += (1 - w) * l["n_contacts"]
        bout += (1 - w) * l["n_bonded"]
    return (bin_ / cin if cin else float("nan")), (bout / cout if cout else float("nan"))


def shear_rows(series):
    return [{k: fnum(v) for k, v in r.items()} for r in series if r["stage"] == "shear"]


def mean_window(rows, g, key):
    vals = [r[key] for r in rows if g - Q_WINDOW < r["gamma"] <= g + 1e-9]
    return sum(vals) / len(vals) if vals else float("nan")


def analyse(rdir, d_mean=D_MEAN):
    series, prof, summary, partial = run_files(rdir)
    rows = shear_rows(series)
    if not rows:
        return None
    P = profiles(prof, max((int(r["stage"]) for r in prof), default=0))
    g_end = rows[-1]["gamma"]
    out = {"partial": partial, "gamma_end": g_end, "rows": rows, "profiles": P, "at": {}}
    if summary:
        out["summary"] = summary
    for i, (g, L) in enumerate(P):
        key = round(g, 1) if abs(g - round(g, 1)) < 0.01 else round(g, 3)
        H, lo, hi = cumulative_band(g, L)
        kin, kout = kappa_in_out(L, lo, hi)
        rec = {"gamma": g, "H_d": H / d_mean, "height_d": (L[-1]["y_hi"] - L[0]["y_lo"]) / d_mean,
               "kappa_in": kin, "kappa_out": kout}
        if i > 0:
            ga, La = P[i - 1]
            rb, du, edges, ymid = incremental(ga, La, g, L)
            Hi, loi, hii = band_of(edges, ymid, list(du))
            kin_i, kout_i = kappa_in_out(L, loi, hii)
            rec.update({"H_inc_d": Hi / d_mean, "inc_from": ga, "kappa_in_inc": kin_i, "kappa_out_inc": kout_i})
        for k, col in (("q_over_p", None), ("e", "void_ratio"), ("kappa", "kappa")):
            if col is None:
                qs = [r["q_star"] / r["p_star"] for r in rows if g - Q_WINDOW < r["gamma"] <= g + 1e-9 and r["p_star"] > 0]
                rec[k] = sum(qs) / len(qs) if qs else float("nan")
            else:
                rec[k] = mean_window(rows, g, col)
        out["at"][key] = rec
    return out


def fmt(x, nd=2):
    return "-" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{nd}f}"


def report(work, outdir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    outdir.mkdir(parents=True, exist_ok=True)
    times = json.loads((work / "timings.json").read_text()) if (work / "timings.json").exists() else {}
    all_cases = cases()
    (outdir / "cases").mkdir(exist_ok=True)
    for name in all_cases:
        src = work / "cases" / f"{name}.toml"
        if src.exists():
            shutil.copyfile(src, outdir / "cases" / f"{name}.toml")
    res = {}
    for name in all_cases:
        rdir = work / "runs" / name
        if not (rdir / "series.csv").exists() and not (rdir / "series.csv.tmp").exists():
            continue
        if name.startswith(("agg_", "dens_")):
            if (rdir / "summary.json").exists():
                (outdir / "runs" / name).mkdir(parents=True, exist_ok=True)
                shutil.copyfile(rdir / "summary.json", outdir / "runs" / name / "summary.json")
            continue
        R = analyse(rdir)
        if R is None:
            continue
        res[name] = R
        if not R["partial"]:
            (outdir / "runs" / name).mkdir(parents=True, exist_ok=True)
            shutil.copyfile(rdir / "summary.json", outdir / "runs" / name / "summary.json")

    # table.csv: one row per run and profile gamma
    cols = ["run", "gamma", "height_d", "H_d", "H_inc_d", "inc_from", "kappa_in", "kappa_out", "kappa_in_inc",
            "kappa_out_inc", "kappa", "q_over_p", "e"]
    with open(outdir / "table.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for name, R in res.items():
            for key, rec in R["at"].items():
                w.writerow([name] + [("" if rec.get(c) is None else
                                      (f"{rec[c]:.4f}" if isinstance(rec.get(c), float) else rec.get(c)))
                                     for c in cols[1:]])
    # H(gamma) from the series rows (cemcd's band_thickness_d, every 0.005 of gamma)
    with open(outdir / "h_gamma.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["run", "gamma", "band_thickness_d", "band_kappa", "kappa", "q_star", "p_star", "void_ratio"])
        for name, R in res.items():
            for r in R["rows"]:
                w.writerow([name, f"{r['gamma']:.4f}", fmt(r["band_thickness_d"], 3), fmt(r["band_kappa"], 4),
                            fmt(r["kappa"], 4), fmt(r["q_star"], 5), fmt(r["p_star"], 5), fmt(r["void_ratio"], 4)])
    # table.md
    md = ["| run | gamma | H/<d> (cumulative, cemcd) | H/<d> (increment) | kappa in / out (cumulative band) | "
          "kappa in / out (increment's band) | kappa (all) | q*/p* | e |",
          "|---|---:|---:|---:|---|---|---:|---:|---:|"]
    for name, R in res.items():
        for key, rec in R["at"].items():
            inc = (f"{fmt(rec.get('H_inc_d'), 1)} ({rec['inc_from']:.2f}-{rec['gamma']:.2f})"
                   if "H_inc_d" in rec else "-")
            md.append(f"| {name}{' (partial)' if R['partial'] else ''} | {rec['gamma']:.3f} | {fmt(rec['H_d'], 1)} "
                      f"of {fmt(rec['height_d'], 1)} | {inc} | {fmt(rec['kappa_in'])} / {fmt(rec['kappa_out'])} | "
                      f"{fmt(rec.get('kappa_in_inc'))} / {fmt(rec.get('kappa_out_inc'))} | {fmt(rec['kappa'])} | "
                      f"{fmt(rec['q_over_p'], 3)} | {fmt(rec['e'], 3)} |")
    md += ["", "| run | gamma reached | steps | mean sweeps per step | steps at max_iter | CPU s | wall s |",
           "|---|---:|---:|---:|---:|---:|---:|"]
    for name, R in res.items():
        s = R.get("summary")
        t = times.get(name, {})
        if s:
            md.append(f"| {name} | {R['gamma_end']:.3f} | {s['stages'][-1]['steps']['value']} | "
                      f"{s['mean_iterations']['value']:.0f} | {s['unconverged_steps']['value']} | "
                      f"{t.get('cpu_s', '-')} | {t.get('wall_s', '-')} |")
        else:
            md.append(f"| {name} (partial: stopped) | {R['gamma_end']:.3f} | - | - | - | {t.get('cpu_s', '-')} | "
                      f"{t.get('wall_s', '-')} |")
    (outdir / "table.md").write_text("\n".join(md) + "\n")
    (outdir / "timings.json").write_text(json.dumps({k: v for k, v in sorted(times.items())
                                                     if k in all_cases}, indent=1) + "\n")

    # figure: per shear, H(gamma) and the last profiles
    colors = {"base": "k", "dt2": "tab:blue", "tight": "tab:red", "loose": "tab:green"}
    for shear in SHEARS:
        names = [n for n in res if n.startswith(shear + "_")]
        if not names:
            continue
        fig, ax = plt.subplots(1, 3, figsize=(15, 4.8))
        for n in names:
            var = n[len(shear) + 1:]
            R = res[n]
            c = colors.get(var, "grey")
            g = [r["gamma"] for r in R["rows"]]
            ax[0].plot(g, [r["band_thickness_d"] for r in R["rows"]], color=c,
                       label=f"{var}: cumulative (cemcd)" + (" partial" if R["partial"] else ""))
            inc = [(rec["inc_from"], rec["gamma"], rec["H_inc_d"]) for rec in R["at"].values() if "H_inc_d" in rec]
            for a, b, h in inc:
                ax[0].plot([a, b], [h, h], color=c, ls="--", lw=1.5)
            if inc:
                ax[0].plot([], [], color=c, ls="--", label=f"{var}: increment between profiles")
            ax[0].plot(g, [r["y_wall"] / D_MEAN for r in R["rows"]], color=c, ls=":", lw=0.8)
            if not R["profiles"]:
                continue
            gl, L = R["profiles"][-1]
            ok, y0, y1 = profile_arrays(L)
            ax[1].plot([l["x_over_xwall"] for l in ok], [l["y_over_ywall"] for l in ok], color=c,
                       label=f"{var}: cumulative, gamma {gl:.2f}")
            if len(R["profiles"]) > 1:
                ga, La = R["profiles"][-2]
                rb, du, _, _ = incremental(ga, La, gl, L)
                ax[1].plot(du, rb, color=c, ls="--", label=f"{var}: increment {ga:.2f}-{gl:.2f}")
            ax[2].plot([l["kappa"] for l in L if not math.isnan(l["kappa"])],
                       [l["y_over_ywall"] for l in L if not math.isnan(l["kappa"])], color=c,
                       label=f"{var}, gamma {gl:.2f}")
        ax[0].plot([], [], color="grey", ls=":", lw=0.8, label="sample height (dotted)")
        ax[0].set(xlabel="gamma", ylabel="band thickness H / <d>", title=f"{shear}: H(gamma), N = {N}")
        ax[0].legend(fontsize=7)
        ax[1].set(xlabel="x / x_wall", ylabel="y / y_wall", title="last displacement profile", xlim=(-0.1, 1.1))
        ax[1].legend(fontsize=7)
        ax[2].set(xlabel="kappa (layer)", ylabel="y / y_wall", title="bonded fraction, last profile")
        ax[2].legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(outdir / f"band_{shear}.png", dpi=110)
        plt.close(fig)
    print((outdir / "table.md").read_text())


# ------------------------------------------------------------------ main
def main():
    global N, SEED
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("command", choices=["cases", "run", "report"])
    ap.add_argument("names", nargs="*")
    ap.add_argument("--work", type=Path, default=Path("/tmp/band"))
    ap.add_argument("--n", type=int, default=N, help=f"disks (default {N})")
    ap.add_argument("--seed", type=int, default=SEED, help=f"the sample's seed (default {SEED})")
    ap.add_argument("--out", type=Path, default=Path(__file__).resolve().parents[2] / "results" / "band-2500")
    a = ap.parse_intermixed_args()
    N, SEED = a.n, a.seed
    if a.command == "cases":
        write_cases(a.work)
    elif a.command == "run":
        run(a.work, a.names)
    else:
        report(a.work, a.out)


if __name__ == "__main__":
    main()
