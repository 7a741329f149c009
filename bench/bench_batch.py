"""Batch throughput: runs per second of a 200-run Monte Carlo of paper-tracking cut to
100 s, serially, on 1 and on 2 Dask workers; the scaling ratio; peak memory per worker.

  serial         run_batch(workers=0): one Master in this process (the baseline)
  2 processes    the machine's own scaling, without Dask: two plain processes, each
                 running half of the runs serially, started together
  LocalCluster   run_batch(workers=N) end to end, the cluster's start and stop included
  warm cluster   the same batch on an already running LocalCluster of N workers
                 (scheduler=...), so only the runs are timed; the scaling ratio is taken
                 here, with the CPU time the workers used (utilisation = CPU / wall /
                 workers; CPU ms per run rising with 2 busy processes is the machine, not
                 Dask: compare with "2 processes")
Peak memory: ru_maxrss of each worker process after the batch, and of this process.
Every variant's rows are checked to be the same as the serial path's.

    python bench/bench_batch.py [--runs N] [--stop T]
"""

import logging
import multiprocessing
import resource
import time
from concurrent.futures import ProcessPoolExecutor

from common import header, monte_carlo_arguments

from orchestration.batch import RunOptions, montecarlo_specs, run_batch

TARGET_SCALING = 1.8
NAME = "paper-tracking"


def peak_rss_mib():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def serial_part(specs, stop):
    """A plain process's share: (rows, its CPU time in s)."""
    started = time.process_time()
    rows = run_batch(NAME, specs, RunOptions(stop_time=stop), workers=0).rows
    return rows, time.process_time() - started


def ready(_):
    return True


def main():
    arguments = monte_carlo_arguments(__doc__.splitlines()[0])
    from distributed import Client, LocalCluster

    header(f"batch throughput: Monte Carlo of {NAME}, {arguments.runs} runs of "
           f"{arguments.stop:g} s")
    specs = montecarlo_specs(NAME, arguments.runs, arguments.seed)
    options = RunOptions(stop_time=arguments.stop)
    steps = round(arguments.stop / 0.01)
    n = len(specs)

    cpu = time.process_time()
    serial = run_batch(NAME, specs, options, workers=0)
    cpu = time.process_time() - cpu
    reference = serial.rows
    serial_rate = n / serial.wall_time
    print(f"serial (one Master)       {serial.wall_time:7.2f} s  {serial_rate:7.2f} runs/s  "
          f"({serial.wall_time / n / steps * 1e6:.2f} µs/step, {cpu / n * 1e3:.1f} CPU ms/run); "
          f"counts {serial.counts()}")

    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as pool:
        list(pool.map(ready, range(2)))
        started = time.perf_counter()
        halves = list(pool.map(serial_part, (specs[:n // 2], specs[n // 2:]),
                               (arguments.stop,) * 2))
        wall = time.perf_counter() - started
    assert [r for rows, _ in halves for r in rows] == reference
    plain_rate = n / wall
    print(f"2 plain processes         {wall:7.2f} s  {plain_rate:7.2f} runs/s  "
          f"({sum(c for _, c in halves) / n * 1e3:.1f} CPU ms/run): the machine scales "
          f"{plain_rate / serial_rate:.2f}x from one process to two")

    rates = {}
    for workers in (1, 2):
        batch = run_batch(NAME, specs, options, workers=workers)
        assert batch.rows == reference, "rows differ from the serial path"
        print(f"LocalCluster {workers} worker{'s' if workers > 1 else ' '}    "
              f"{batch.wall_time:7.2f} s  {n / batch.wall_time:7.2f} runs/s "
              "(start and stop of the cluster included)")
        with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                          dashboard_address=":0", silence_logs=logging.ERROR) as cluster, \
                Client(cluster) as client:
            run_batch(NAME, specs[:4], options, scheduler=cluster.scheduler_address)  # warm
            before = client.run(time.process_time)
            batch = run_batch(NAME, specs, options, scheduler=cluster.scheduler_address)
            after = client.run(time.process_time)
            assert batch.rows == reference, "rows differ from the serial path"
            rss = client.run(lambda: resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)
        used = sum(after[w] - before[w] for w in before)
        rates[workers] = n / batch.wall_time
        print(f"warm cluster {workers} worker{'s' if workers > 1 else ' '}    "
              f"{batch.wall_time:7.2f} s  {rates[workers]:7.2f} runs/s  "
              f"({used / n * 1e3:.1f} CPU ms/run, utilisation "
              f"{used / batch.wall_time / workers:.0%}); peak RSS per worker "
              + ", ".join(f"{v:.0f} MiB" for v in rss.values()))
    ratio = rates[2] / rates[1]
    print(f"scaling 2 workers / 1 worker (warm): {ratio:.2f}x "
          f"({'meets' if ratio >= TARGET_SCALING else 'misses'} the {TARGET_SCALING}x target); "
          f"the machine's own 2-process scaling {plain_rate / serial_rate:.2f}x, so Dask keeps "
          f"{ratio / (plain_rate / serial_rate):.0%} of it; 2 workers / serial: "
          f"{rates[2] / serial_rate:.2f}x")
    print(f"peak RSS of this (client, scheduler) process: {peak_rss_mib():.0f} MiB")


if __name__ == "__main__":
    main()
