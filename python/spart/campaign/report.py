"""The campaign's report: pass rate with a Wilson interval, metric percentiles, the worst cases
with their seeds, each metric's most influential parameter, and PNG plots, in DIR/_report/
(report.md and the PNGs; "_" keeps them out of pandas.read_parquet(DIR))."""

from __future__ import annotations

import math
import pathlib

import numpy as np

from .engine import REPORT_DIR, read

PERCENTILES = (1, 5, 50, 95, 99)


def wilson(k, n, confidence=0.95):
    """Wilson score interval of a proportion k / n."""
    if n == 0:
        return 0.0, 1.0
    from statistics import NormalDist

    z = NormalDist().inv_cdf(0.5 + confidence / 2)
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return (0.0 if k == 0 else max(0.0, centre - half)), (1.0 if k == n else min(1.0, centre + half))


def _worst_first(spec, metric):
    """True when large values of the metric are the bad ones."""
    for r in spec.requirements:
        if r.metric == metric:
            return r.max is not None
    return True


def _influence(df, parameters, metric):
    """(parameter, Spearman rank correlation) of the parameter most correlated with the metric."""
    y = df[metric].rank().to_numpy()
    best = (None, 0.0)
    for p in parameters:
        x = df[p].rank().to_numpy()
        if len(x) < 3 or np.ptp(x) == 0 or np.ptp(y) == 0:
            continue
        rho = float(np.corrcoef(x, y)[0, 1])
        if math.isfinite(rho) and abs(rho) > abs(best[1]):
            best = (p, rho)
    return best


def summarize(spec, df, worst=5, confidence=0.95):
    """The report's figures as a dict (see report())."""
    n = len(df)
    counts = {s: int((df["status"] == s).sum()) for s in ("pass", "miss", "error")}
    ok = df[df["status"] != "error"]
    metrics = {}
    for m in spec.metrics:
        values = ok[m].to_numpy(dtype=float)
        bad_high = _worst_first(spec, m)
        order = ok.sort_values(m, ascending=not bad_high, kind="stable").head(worst)
        metrics[m] = dict(
            percentiles={p: float(np.percentile(values, p)) for p in PERCENTILES} if len(values) else {},
            mean=float(values.mean()) if len(values) else math.nan,
            worst=[dict(case=int(r.case), seed=int(r.seed), value=float(getattr(r, m)), status=r.status)
                   for r in order.itertuples()],
            influence=_influence(ok, spec.parameter_columns, m) if len(ok) else (None, 0.0))
    requirements = [dict(requirement=f"{r.metric} {r}", met=int(sum(r.met(v) for v in ok[r.metric])), of=len(ok))
                    for r in spec.requirements]
    reasons = df.loc[df["status"] == "error", "reason"].value_counts().head(10)
    return dict(name=spec.name, cases=n, expected=spec.cases, counts=counts,
                pass_rate=counts["pass"] / n if n else math.nan,
                interval=wilson(counts["pass"], n, confidence), confidence=confidence,
                metrics=metrics, requirements=requirements, reasons={str(k): int(v) for k, v in reasons.items()})


def _plots(spec, df, s, folder):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ok = df[df["status"] != "error"]
    files = {}
    for m in spec.metrics:
        if ok.empty:
            break
        fig, ax = plt.subplots(figsize=(5, 3.2))
        ax.hist(ok[m], bins=min(40, max(5, len(ok) // 5)), color="tab:blue", alpha=0.8)
        for r in spec.requirements:
            if r.metric == m:
                for bound in (r.max, r.min):
                    if bound is not None:
                        ax.axvline(bound, color="tab:red", ls="--", label=f"requirement {r}")
                ax.legend(fontsize=7)
        ax.set_xlabel(m)
        ax.set_ylabel("cases")
        fig.tight_layout()
        files[("hist", m)] = f"hist_{m}.png"
        fig.savefig(folder / files[("hist", m)], dpi=90)
        plt.close(fig)
        parameter, rho = s["metrics"][m]["influence"]
        if parameter is None:
            continue
        fig, ax = plt.subplots(figsize=(5, 3.2))
        colours = ok["status"].map({"pass": "tab:green", "miss": "tab:orange"}).fillna("tab:red")
        ax.scatter(ok[parameter], ok[m], s=8, c=colours)
        ax.set_xlabel(parameter)
        ax.set_ylabel(m)
        ax.set_title(f"Spearman {rho:+.2f} (green pass, orange miss)", fontsize=8)
        fig.tight_layout()
        files[("scatter", m)] = f"scatter_{m}.png"
        fig.savefig(folder / files[("scatter", m)], dpi=90)
        plt.close(fig)
    return files


def report(spec, out, plots=True, worst=5):
    """Write DIR/_report/report.md (and its PNGs); returns its path."""
    df = read(out)
    df = df[df["case"] < spec.cases]
    folder = pathlib.Path(out) / REPORT_DIR
    folder.mkdir(exist_ok=True)
    s = summarize(spec, df, worst)
    files = _plots(spec, df, s, folder) if plots else {}
    lo, hi = s["interval"]
    c = s["counts"]
    spec_ref = spec.path or "SPEC"
    lines = [f"# Campaign {s['name']}", "",
             f"{s['cases']} of {s['expected']} cases in the dataset: {c['pass']} pass, {c['miss']} miss "
             f"(a requirement missed), {c['error']} error (the run failed).", "",
             f"**Pass rate {100 * s['pass_rate']:.1f} %**, {100 * s['confidence']:.0f} % Wilson interval "
             f"[{100 * lo:.1f} %, {100 * hi:.1f} %].", ""]
    if s["requirements"]:
        lines += ["| requirement | met | of |", "|---|---:|---:|"]
        lines += [f"| {r['requirement']} | {r['met']} | {r['of']} |" for r in s["requirements"]]
        lines.append("")
    if s["reasons"]:
        lines += ["## Errors", "", "| reason | cases |", "|---|---:|"]
        lines += [f"| {k.replace('|', '/')} | {v} |" for k, v in s["reasons"].items()]
        lines.append("")
    lines += ["## Metrics", "", "Over the cases that ran (pass and miss).", "",
              "| metric | " + " | ".join(f"p{p}" for p in PERCENTILES) + " | mean | most influential (Spearman) |",
              "|---|" + "---:|" * (len(PERCENTILES) + 1) + "---|"]
    for m, v in s["metrics"].items():
        ps = " | ".join(f"{v['percentiles'].get(p, math.nan):.4g}" for p in PERCENTILES)
        parameter, rho = v["influence"]
        lines.append(f"| {m} | {ps} | {v['mean']:.4g} | {parameter or '-'} ({rho:+.2f}) |")
    lines += ["", "## Worst cases", "",
              f"Rerun one alone: `python -m spart.campaign rerun {spec_ref} --case K`.", ""]
    for m, v in s["metrics"].items():
        worst_text = ", ".join(f"case {w['case']} (seed {w['seed']}): {w['value']:.4g}" for w in v["worst"])
        lines.append(f"- **{m}** ({'largest' if _worst_first(spec, m) else 'smallest'}): {worst_text}")
    if files:
        lines += ["", "## Plots", ""]
        for m in spec.metrics:
            for kind in ("hist", "scatter"):
                if (kind, m) in files:
                    lines.append(f"![{kind} {m}]({files[(kind, m)]})")
    path = folder / "report.md"
    path.write_text("\n".join(lines) + "\n")
    return path
