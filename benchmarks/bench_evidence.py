"""Benchmark of the evidence posterior (reconstruct). Prints figures; asserts nothing.

    python benchmarks/bench_evidence.py [--repeat N] [--n N]

The case: throw (18.0, 0.3) m, first ground contact (9.0, 0.5) m, vehicle rest (24.0, 0.6) m,
impact point sd 0.8 m, the Fig 6 spreads, a_2 ~ N(0.7, 0.05). Each time is the median of
``--repeat`` runs after one warm-up, with their range, and the speed range of the same
n with the Fig 6 spreads (one throw) runs beside it in the same process, so that the ratio
holds on a loaded machine. Goals: reconstruct within 3x speed_range at n = 10^6; peak
memory <= 200 bytes per draw (tracemalloc's peak during one call above the memory before it,
the result included); an effective sample >= 20 % of n whenever the sharpest item has
sd >= 0.05 m (the ESS table at the end). The ratio is printed of the medians and of the
minimums (the figure least moved by other work on a shared machine).

Measured (``--repeat 5 --breakdown``, 2 cores, load average 4.5): speed_range 0.171 s,
reconstruct 0.381 s, 2.23x (medians), 2.30x (minimums); 106 bytes a draw; ESS 67.1 %.
docs/performance.md gives the runs, the breakdown and the figures before.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
import tracemalloc

import pedthrow as pt

CASE = dict(throw=(18.0, 0.3), ground_contact=(9.0, 0.5), vehicle_rest=(24.0, 0.6),
            impact_point_sd=0.8, a_2=pt.Normal(0.7, 0.05), **pt.FIG6_SPREADS)

SHARP = {  # the ESS goal: every item at sd 0.05 m (the speed 0.5 m/s); the values are the
    # model's at 16 m/s with the Fig 6 means, a_2 = 0.7 and the impact point where estimated
    "throw, Fig 6": dict(throw=(18.29, 0.05), **pt.FIG6_SPREADS),
    "throw + ground contact, impact sd 0.8": dict(
        throw=(18.29, 0.05), ground_contact=(9.96, 0.05), impact_point_sd=0.8,
        **pt.FIG6_SPREADS),
    "throw + vehicle rest, impact sd 0.8": dict(
        throw=(18.29, 0.05), vehicle_rest=(19.27, 0.05), impact_point_sd=0.8,
        a_2=pt.Normal(0.7, 0.05), **pt.FIG6_SPREADS),
    "throw + contact + vehicle rest, impact sd 0.8": dict(
        throw=(18.29, 0.05), ground_contact=(9.96, 0.05), vehicle_rest=(19.27, 0.05),
        impact_point_sd=0.8, a_2=pt.Normal(0.7, 0.05), **pt.FIG6_SPREADS),
    "ground contact alone": dict(ground_contact=(9.96, 0.05), **pt.FIG6_SPREADS),
    "vehicle rest alone": dict(vehicle_rest=(19.27, 0.05), a_2=pt.Normal(0.7, 0.05),
                               **pt.FIG6_SPREADS),
    "rest gap + speed (0.5 m/s)": dict(rest_gap=(0.98, 0.05), speed=(16.0, 0.5),
                                       a_2=pt.Normal(0.7, 0.05), **pt.FIG6_SPREADS),
    "rest gap alone": dict(rest_gap=(0.98, 0.05), a_2=pt.Normal(0.7, 0.05),
                           **pt.FIG6_SPREADS),
}


def timed(func, repeat):
    func()  # warm-up
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        func()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), min(times), max(times)


def peak_bytes(func) -> float:
    tracemalloc.start()
    before = tracemalloc.get_traced_memory()[0]
    result = func()
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    del result
    return peak - before


def breakdown(call) -> None:
    """Cumulative time of the parts of one call (cProfile; its overhead inflates the total a
    little, the shares hold)."""
    import cProfile
    import pstats

    profile = cProfile.Profile()
    profile.runcall(call)
    stats = pstats.Stats(profile).stats
    parts = {
        "the whole call": [("evidence.py", "reconstruct")],
        "  pilots and the final sample (_sample)": [("evidence.py", "_sample")],
        "    the exact inverse (vehicle_speed)": [("reconstruction.py", "vehicle_speed")],
        "    Eqs 1-10 and ds_p/dv (kernel)": [("evidence.py", "_forward")],
        "    Eq 11 (vehicle travel)": [("evidence.py", "_vehicle_travel")],
        "    drawing from the proposals": [("evidence.py", "draw")],
        "    the priors' densities": [("evidence.py", "log_prior")],
        "    the proposals' densities and their mixture": [
            ("evidence.py", "logpdf_at"), ("evidence.py", "distance"),
            ("evidence.py", "_log_sum_exp")],
        "  the checks of each item (leave-one-out)": [("evidence.py", "_check")],
        "  percentiles of the speed (all draws)": [("evidence.py", "_weighted_quantiles")],
    }
    print("  where the time goes (cProfile, cumulative; _sample includes the refits of the "
          "checks):")
    for label, functions in parts.items():
        total = sum(v[3] for k, v in stats.items()
                    if any(k[0].endswith(file) and k[2] == name for file, name in functions))
        print(f"    {label:<46} {total:6.3f} s")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--n", type=int, default=10**6)
    parser.add_argument("--breakdown", action="store_true",
                        help="also print where one call spends its time (cProfile)")
    args = parser.parse_args()
    n, repeat = args.n, args.repeat
    print(f"pedthrow {pt.__version__}: reconstruct, medians of {repeat} runs (min-max), "
          f"n = {n:,}, load average {os.getloadavg()[0]:.2f}")

    def mc():
        return pt.speed_range(18.0, **pt.FIG6_SPREADS, n=n, seed=1)

    def posterior():
        return pt.reconstruct(**CASE, n=n, seed=1)

    t_mc, lo_mc, hi = timed(mc, repeat)
    print(f"{'speed_range(18.0, Fig 6 spreads)':<58} {t_mc:7.3f} s ({lo_mc:.3f}-{hi:.3f})")
    t_post, lo, hi = timed(posterior, repeat)
    print(f"{'reconstruct(throw, ground contact, vehicle rest, impact sd)':<58} {t_post:7.3f} s"
          f" ({lo:.3f}-{hi:.3f})")
    print(f"  ratio {t_post / t_mc:.2f}x speed_range, medians (goal <= 3); {lo / lo_mc:.2f}x "
          "minimums")
    peak = peak_bytes(posterior)
    print(f"  peak memory {peak / n:.0f} bytes/draw (goal <= 200), speed_range "
          f"{peak_bytes(mc) / n:.0f} bytes/draw")
    p = posterior()
    print(f"  ESS {p.ess:,.0f} = {p.ess / n:.1%} of n, Pareto k {p.pareto_k:.2f}, refused "
          f"{p.refused}; speed {p.low * 3.6:.2f} / {p.median * 3.6:.2f} / {p.high * 3.6:.2f} "
          "km/h (5/50/95 %)")
    print(f"  {p.method}")
    for c in p.checks.values():
        print(f"  check {c.item:<15} P = {c.probability:.4f} ({c.method}); conflict "
              f"{c.conflict}")
    if args.breakdown:
        breakdown(posterior)
    print()
    print("ESS as a share of n (n = 100,000, seed 1), the sharpest item at sd 0.05 m:")
    for label, case in SHARP.items():
        t0 = time.perf_counter()
        try:
            q = pt.reconstruct(**case, n=100_000, seed=1)
            print(f"  {label:<46} ESS {q.ess / q.n:6.1%}  k {q.pareto_k:5.2f}  "
                  f"{time.perf_counter() - t0:5.2f} s  conflicts {len(q.conflicts)}")
        except pt.DomainError as error:
            print(f"  {label:<46} refused: {error}")


if __name__ == "__main__":
    main()
