"""Batch throughput of the two engines: a 200-run Monte Carlo of paper-tracking cut to
100 s (the runs of bench_batch.py) with --engine master (the two FMUs under the fmpy master)
and --engine loop (the pair in the AttitudeLoop FMU), serially and on warm LocalClusters of
1 and 2 workers, the same runs, timed in the same process one after the other; the rows of
both engines are checked to be the same (but for the log messages, which name the loop's
instance).

    python bench/bench_engines.py [--runs N] [--stop T]
"""

import logging

from common import header, monte_carlo_arguments

from orchestration.batch import RunOptions, montecarlo_specs, run_batch

NAME = "paper-tracking"
ENGINES = ("master", "loop")


def without_messages(rows):
    return [{k: v for k, v in row.items() if k != "messages"} for row in rows]


def main():
    arguments = monte_carlo_arguments(__doc__.splitlines()[0])
    from distributed import Client, LocalCluster

    header(f"engines: Monte Carlo of {NAME}, {arguments.runs} runs of {arguments.stop:g} s")
    specs = montecarlo_specs(NAME, arguments.runs, arguments.seed)
    n = len(specs)
    rates = {}
    for workers in (0, 1, 2):
        cluster = client = None
        if workers:
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                   dashboard_address=":0", silence_logs=logging.ERROR)
            client = Client(cluster)
        try:
            rows = {}
            for engine in ENGINES:
                options = RunOptions(stop_time=arguments.stop, engine=engine)
                where = {"workers": 0} if not workers else {"scheduler": cluster.scheduler_address}
                if workers:
                    run_batch(NAME, specs[:4], options, **where)   # warm
                batch = run_batch(NAME, specs, options, **where)
                rows[engine] = without_messages(batch.rows)
                rates[workers, engine] = n / batch.wall_time
                label = "serial" if not workers else f"{workers} worker{'s' if workers > 1 else ''}"
                print(f"{label:<10} engine {engine:<7} {batch.wall_time:7.2f} s  {rates[workers, engine]:7.2f} runs/s"
                      f"  counts {batch.counts()}")
            assert rows["loop"] == rows["master"], "the engines' rows differ"
            print(f"{'':<10} loop / master: {rates[workers, 'loop'] / rates[workers, 'master']:.2f}x")
        finally:
            if client is not None:
                client.close()
                cluster.close()


if __name__ == "__main__":
    main()
