"""Benchmark of the sizing sweep: cases per second in one nws-case process, on the local process
pool (all cores) and on a local Dask cluster (2 worker processes, 1 thread each).

Usage (after scripts/size has built the FMU and nws-case, or with $NWS_FMU and $NWS_CASE):

    PYTHONPATH=scripts .venv/bin/python -m sizing.bench [--cases 200] [--stop-time 20] [--integrator 0|1]

For instruction counts, which are repeatable on a loaded machine, `--write-lines FILE` writes
the case lines instead of running them (the bench's cases, or with `--case-file TOML --every N`
every N-th validated case of a case file), to feed nws-case under callgrind:

    PYTHONPATH=scripts .venv/bin/python -m sizing.bench --case-file scripts/cases/default.toml \
        --every 10 --integrator 1 --write-lines /tmp/lines.jsonl
    valgrind --tool=callgrind target/release/nws-case --fmu build/NoseWheelSteering.fmu < /tmp/lines.jsonl

Every case is a hand-wheel step (5°–70°) at 0–4 m/s, `--stop-time` s at 1 ms steps, the
default matrix's typical case, with the FMU's `integrator` (0 fixed-substep RK4, 1 the
error-controlled one, the default) unless `--integrator` sets it. Prints one line per way of
running; the results of the three runs are checked to be identical, and every case must run
to its end.

These cases leave the model's validity range (the transient needs more than the supply
pressure, the steady turn takes the linear tyre past its slip limit: docs/model.md §7), which
the FMU reports as a warning. nws-case runs a case to its end whatever its flags say (it
reports them); an earlier version stopped at the first warning, and so that the figures stay
comparable with the ones measured then, the benchmark raises the validity limits: `linear_slip_limit` to 1e9 rad and,
in the cases without `limit_torque`, `system_pressure` (and `relief_pressure`, which must not
be below it) to 1e9 Pa. Neither enters the paper's equations other than through the flags,
`required_piston_area` and, with `limit_torque`, the torque limit, which those cases keep:
the computation timed is the cases' own.
"""

from __future__ import annotations

import argparse
import math
import os
import resource
import sys
import time

from sizing import runner
from sizing.cli import default_exe, default_fmu


def make_cases(n: int, stop_time: float, integrator: int | None = None) -> list[str]:
    lines = []
    for i in range(n):
        limit_torque = i % 2 == 1
        parameters = {"limit_torque": limit_torque, "linear_slip_limit": 1e9}
        if not limit_torque:
            parameters.update(system_pressure=1e9, relief_pressure=1e9)
        if integrator is not None:
            parameters["integrator"] = integrator
        case = {
            "id": f"bench/{i:05d}",
            "stop_time": stop_time,
            "step": 1e-3,
            "parameters": parameters,
            "inputs": {"steering_mode": 1, "vx": 4.0 * (i % 9) / 8,
                       "handwheel_cmd": {"kind": "step", "t0": 1.0, "value": math.radians(5 + (i * 7) % 66)}},
        }
        lines.append(runner.case_line(case))
    return lines


def case_file_lines(a) -> list[str]:
    """Every `a.every`-th validated case of `a.case_file`, with `integrator` set if asked."""
    import json
    from pathlib import Path

    from sizing import cli
    from sizing.fmu import read_model

    model = read_model(a.nws_case, a.fmu)
    cases = cli.validated(Path(a.case_file), Path(a.nws_case), Path(a.fmu), model)
    lines = []
    for c in cases[:: max(1, a.every)]:
        case = json.loads(runner.case_line(c.json))
        if a.integrator is not None:
            case.setdefault("parameters", {})["integrator"] = a.integrator
        lines.append(runner.case_line(case))
    return lines


def child_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def report(label: str, n: int, steps: int, seconds: float, cores: int, cpu: float | None = None):
    rate = n / seconds
    cpu_text = f", CPU {cpu / (n * steps) * 1e6:.2f} µs per step" if cpu is not None else ""
    print(f"{label:<38} {n:6d} cases {seconds:8.2f} s {rate:9.1f} cases/s "
          f"(wall {seconds / (n * steps) * 1e6 * cores:.2f} µs per 1 ms step per core{cpu_text})")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="sizing.bench", description=__doc__.split("\n\n")[0])
    p.add_argument("--cases", type=int, default=200)
    p.add_argument("--stop-time", type=float, default=20.0)
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    p.add_argument("--dask-workers", type=int, default=2)
    p.add_argument("--integrator", type=int, choices=(0, 1), default=None,
                   help="the FMU's integrator parameter (default: the FMU's default)")
    p.add_argument("--fmu", default=str(default_fmu()))
    p.add_argument("--nws-case", default=str(default_exe()))
    p.add_argument("--write-lines", metavar="FILE", help="write the case lines to FILE and run nothing")
    p.add_argument("--case-file", metavar="TOML", help="with --write-lines: the cases of a case file")
    p.add_argument("--every", type=int, default=1, help="with --case-file: every N-th case, sorted by id")
    a = p.parse_args(argv)
    if a.write_lines:
        lines = (case_file_lines(a) if a.case_file else make_cases(a.cases, a.stop_time, a.integrator))
        with open(a.write_lines, "w") as f:
            f.writelines(line + "\n" for line in lines)
        print(f"wrote {len(lines)} case lines to {a.write_lines}")
        return 0
    lines = make_cases(a.cases, a.stop_time, a.integrator)
    steps = round(a.stop_time / 1e-3)
    ids = [runner.batch_ids([x])[0] for x in lines]
    quiet = runner.Progress(len(lines), "none")
    load = os.getloadavg()[0]
    which = "the FMU's default" if a.integrator is None else str(a.integrator)
    print(f"sizing benchmark: {a.cases} cases of {a.stop_time:g} s at 1 ms ({steps} steps each), "
          f"integrator {which}, {os.cpu_count()} cores, load average {load:.1f} before the start")

    t, c = time.perf_counter(), child_cpu()
    single = runner.collect(runner.run_nws_case(a.nws_case, a.fmu, lines[: max(1, a.cases // 4)]),
                            ids[: max(1, a.cases // 4)])
    report("one nws-case process (1 core)", len(single), steps, time.perf_counter() - t, 1, child_cpu() - c)

    batches = runner.split(lines, runner.default_batch_size(len(lines), a.workers))
    t, c = time.perf_counter(), child_cpu()
    local = runner.collect(runner.run_local(batches, a.nws_case, a.fmu, a.workers, quiet), ids)
    report(f"local process pool ({a.workers} processes)", len(local), steps, time.perf_counter() - t, a.workers,
           child_cpu() - c)

    from distributed import Client, LocalCluster

    from sizing import cluster as dask_driver

    with LocalCluster(n_workers=a.dask_workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address="127.0.0.1:0") as cluster, Client(cluster) as client:
        client.wait_for_workers(a.dask_workers)
        batches = runner.split(lines, runner.default_batch_size(len(lines), a.dask_workers))
        t = time.perf_counter()
        results, _ = dask_driver.run(client, cluster.scheduler_address, batches, a.nws_case, a.fmu, quiet,
                                     lambda r: None, 300.0)
        dask = runner.collect(results, ids)
        report(f"local Dask cluster ({a.dask_workers} workers)", len(dask), steps, time.perf_counter() - t,
               a.dask_workers)
    assert local == dask, "the Dask results differ from the local ones"
    failed = [k for k, r in local.items() if "error" in r]
    assert not failed, f"{len(failed)} cases did not run to the end: {local[failed[0]]['error']}"
    assert all(single[k] == local[k] for k in single)
    return 0


if __name__ == "__main__":
    sys.exit(main())
