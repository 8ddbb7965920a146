#!/usr/bin/env python3
"""One method against fusion over the seeds of scripts/generalization_seeds.sh.

    python3 scripts/peer_table.py OUT METHOD "LABEL" [SEED ...]   (seeds 1 ... 8)

Reads OUT/seed_K/summary.json and prints a Markdown table: per held-out suite, fusion's pooled
TPR, our MaxEnt baseline's and METHOD's, averaged over the seeds; fusion − METHOD with a 95 %
interval (each seed's paired bootstrap over its trials, `fusion_minus` in summary.json,
combined over the seeds as independent normal errors); METHOD's goal switches per trial
without a change of mind; and the means over the suites.
"""
import json
import sys


def main(argv):
    if len(argv) < 4:
        sys.exit(f"usage: {argv[0]} OUT METHOD LABEL [SEED ...]")
    out, method, label = argv[1], argv[2], argv[3]
    seeds = argv[4:] or [str(s) for s in range(1, 9)]
    suites = {}  # suite -> {"fusion": [...], "bayes": [...], method: [...], "se": [...], "steady": [...]}
    for s in seeds:
        try:
            summary = json.load(open(f"{out}/seed_{s}/summary.json"))
        except OSError as e:
            sys.exit(f"{argv[0]}: {e}")
        for fold in summary["folds"]:
            for suite in fold["suites"]:
                cell = suites.setdefault(f"{fold['held_out']}/{suite['suite']}", {})
                for r in suite["results"]:
                    if r["method"] in ("fusion", "bayes", method):
                        cell.setdefault(r["method"], []).append(r["tpr_pooled"])
                    if r["method"] == method:
                        lo, hi = r["fusion_minus"]["ci95"]
                        cell.setdefault("se", []).append((hi - lo) / (2 * 1.96))
                        cell.setdefault("steady", []).append(r["switches_per_steady_trial"])
    mean = lambda v: sum(v) / len(v)
    missing = [k for k, c in suites.items() if len(c.get(method, [])) != len(seeds)]
    if missing:
        sys.exit(f"{argv[0]}: no '{method}' in every seed's report for {', '.join(missing)}")
    print(f"| held-out suite | fusion | MaxEnt (ours) | {label} | fusion − {label} [95 % CI] | {label} steady switches |")
    print("|---|---|---|---|---|---|")
    for key, c in suites.items():
        gap = 100 * (mean(c["fusion"]) - mean(c[method]))
        half = 100 * 1.96 * sum(x * x for x in c["se"]) ** 0.5 / len(c["se"])
        print(f"| {key} | {100 * mean(c['fusion']):.1f} | {100 * mean(c['bayes']):.1f} | {100 * mean(c[method]):.1f} | "
              f"{gap:+.1f} [{gap - half:+.1f}, {gap + half:+.1f}] | {mean(c['steady']):.2f} |")
    avg = lambda m: 100 * mean([mean(c[m]) for c in suites.values()])
    print(f"| mean of {len(suites)} | {avg('fusion'):.2f} | {avg('bayes'):.2f} | {avg(method):.2f} | | |")


if __name__ == "__main__":
    main(sys.argv)
