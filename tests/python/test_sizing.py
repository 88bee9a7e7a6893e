"""The sizing sweep (scripts/size, scripts/sizing, nws-case): local runs and the same cases on a
dask.distributed cluster (identical bytes), what survives when workers, every worker or the
scheduler die (nothing lost; --resume gives the bytes of an uninterrupted run), one-line
failures, refused resumes and damaged results files, the multi-machine recipe of
docs/cluster.md over TLS, reproducible FMU builds, bad case files refused before any
simulation with the line and the field of every error, and the closed-form checks of the
default case's sizing figures.

Every Dask scheduler and worker is a subprocess started here and stopped here, bound to
127.0.0.1 only (comm and dashboard); each cluster checks the listening sockets of all its
processes when it starts. Each worker runs in its own empty folder with its own cache, with no
PYTHONPATH: it has nothing of the repository.
"""

from __future__ import annotations

import csv
import json
import math
import os
import re
import shutil
import signal
import socket
import stat
import subprocess
import sys
import threading
import time
from pathlib import Path

import psutil
import pytest

from conftest import fmu_path

REPO = Path(__file__).resolve().parents[2]
BIN = Path(sys.executable).parent
PNGS = ("envelope.png", "tracking.png", *(f"fig{n:02d}_" for n in range(5, 14)))
LOOPBACK = "127.0.0.1"

# A few dozen cases; all but the default one are short (3 s) to keep the test quick.
CASES = """\
[defaults]
stop_time = 3.0
step = 0.001

[[case]]
id = "default"
description = "model.md §5"
stop_time = 20.0
steering_mode = 1
vx = 3.0
handwheel_cmd = { kind = "step", t0 = 1.0, value_deg = 5.0 }

[[matrix]]
name = "hw"
steering_mode = 1
vx = [0.0, 1.5, 3.0, 4.0]
handwheel_cmd = { kind = "step", t0 = 0.5, value_deg = [5.0, 35.0, 70.0] }
limit_torque = [false, true]

[[matrix]]
name = "ramp"
vx = [0.5, 3.0]
handwheel_cmd = { kind = "ramp", t0 = 0.5, value_deg = 20.0, rate_deg = 10.0 }

[[matrix]]
name = "pedal"
steering_mode = 2
vx = [1.0, 4.0]
pedal_cmd = { kind = "step", t0 = 0.5, value_deg = 6.0 }

[[matrix]]
name = "castor"
vx = [1.0, 3.0]
handwheel_cmd = { kind = "step", t0 = 0.2, value_deg = 20.0 }
fault = { on = 1.5, off = 2.0 }

[[matrix]]
name = "gains"
vx = 3.0
handwheel_cmd = { kind = "step", t0 = 0.5, value_deg = 10.0 }
kp = { linspace = [5.0e5, 2.0e6, 3] }

# parameters of issue 5, taken from modelDescription.xml like every other name
[[matrix]]
name = "scrub"
tyre_model = 1
scrub_model = 1
vx = [0.0, 3.0]
handwheel_cmd = { kind = "step", t0 = 0.5, value_deg = 70.0 }
"""
N_CASES = 1 + 24 + 2 + 2 + 2 + 3 + 2

# The kill and resume tests: 24 cases of 100 s (about 0.15 s of CPU each), run a batch of one
# case at a time so that a kill after the first finished batch leaves most of them to do.
N_KILL = 24
KILL_CASES = f"""\
[defaults]
stop_time = 100.0

[[matrix]]
name = "k"
vx = {{ linspace = [0.0, 4.0, {N_KILL}] }}
handwheel_cmd = {{ kind = "step", t0 = 1.0, value_deg = 30.0 }}
"""


# ------------------------------------------------------------------------------ helpers


@pytest.fixture(scope="module")
def nws_case() -> Path:
    """The case runner: $NWS_CASE, else built here (cargo, release)."""
    if os.environ.get("NWS_CASE"):
        path = Path(os.environ["NWS_CASE"])
    else:
        subprocess.run(["cargo", "build", "--release", "-q", "-p", "nws-case", "--bin", "nws-case"],
                       cwd=REPO, check=True)
        path = Path(os.environ.get("CARGO_TARGET_DIR") or REPO / "target") / "release" / "nws-case"
    assert path.is_file(), path
    return path


def env_for(exe: Path) -> dict:
    env = dict(os.environ)
    env.update(PYTHONPATH=str(REPO / "scripts"), NWS_FMU=str(fmu_path()), NWS_CASE=str(exe),
               MPLBACKEND="Agg")
    return env


def size(exe: Path, *args, timeout=300) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "sizing", "--progress", "log", *map(str, args)],
                          env=env_for(exe), capture_output=True, text=True, timeout=timeout, cwd=REPO)


def size_acting(exe: Path, *args, act, timeout=180) -> tuple[int, str, int]:
    """Runs a sweep and calls `act(process)` once, when the first batch has finished. Returns
    the exit status, stderr and the number of cases done when `act` ran."""
    proc = subprocess.Popen([sys.executable, "-m", "sizing", "--progress", "log", *map(str, args)],
                            env=env_for(exe), stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True,
                            cwd=REPO)
    lines, done_at = [], None
    watchdog = threading.Timer(timeout, proc.kill)  # a sweep that hangs fails the test
    watchdog.start()
    try:
        for line in proc.stderr:
            lines.append(line)
            m = re.match(r"sizing: (\d+)/(\d+) cases done", line)
            if m and done_at is None:
                done_at = int(m.group(1))
                act(proc)
        proc.wait(timeout=60)
    finally:
        watchdog.cancel()
    assert proc.returncode != -signal.SIGKILL, f"the sweep hung for {timeout} s:\n" + "".join(lines)
    assert done_at is not None, "no batch finished:\n" + "".join(lines)
    return proc.returncode, "".join(lines), done_at


def write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def read_cases_csv(path: Path) -> list[dict]:
    with path.open(newline="") as fh:
        return list(csv.DictReader(fh))


def assert_each_once(rows: list[dict], n: int):
    ids = [r["id"] for r in rows]
    assert len(ids) == n, f"{len(ids)} rows, expected {n}"
    assert len(set(ids)) == n, "a case appears twice"
    assert ids == sorted(ids), "cases.csv is not sorted by id"
    assert all(r["error"] == "" for r in rows), [r["error"] for r in rows if r["error"]]


def assert_same_outputs(a: Path, b: Path, plots: bool = False):
    """report.md, cases.csv (and the PNG plots) of two output folders, byte for byte."""
    names = ["report.md", "cases.csv"] + (sorted(p.name for p in b.glob("*.png")) if plots else [])
    assert not plots or len(names) == 2 + len(PNGS)
    for name in names:
        assert (a / name).read_bytes() == (b / name).read_bytes(), f"{name} differs: {a} {b}"


def records(out: Path) -> list[dict]:
    """The result records of a results.jsonl (its header and repair notes left out)."""
    lines = (out / "results.jsonl").read_text().splitlines()
    return [json.loads(x)["result"] for x in lines[1:] if '"result"' in x]


def assert_one_line_failure(stderr: str, *words: str) -> str:
    """A failure said in one line, `size: error: ...`, with no traceback and no log noise."""
    lines = [x for x in stderr.splitlines() if x.strip()]
    assert "Traceback" not in stderr, stderr
    assert all(x.startswith(("size: ", "sizing: ")) for x in lines), stderr
    errors = [x for x in lines if x.startswith("size: error: ")]
    assert len(errors) == 1, stderr
    for w in words:
        assert w in errors[0], errors[0]
    return errors[0]


def free_port() -> int:
    with socket.socket() as s:
        s.bind((LOOPBACK, 0))
        return s.getsockname()[1]


def listening(pids: list[int]) -> list[tuple[int, str, str, int]]:
    """(pid, process name, address, port) of every listening socket of the processes and
    their children."""
    out = []
    for pid in pids:
        try:
            root = psutil.Process(pid)
            procs = [root, *root.children(recursive=True)]
        except psutil.NoSuchProcess:
            continue
        for p in procs:
            try:
                conns = p.net_connections(kind="inet")
            except psutil.NoSuchProcess:
                continue
            out += [(p.pid, p.name(), c.laddr.ip, c.laddr.port) for c in conns if c.status == psutil.CONN_LISTEN]
    return out


def assert_loopback_only(pids: list[int]):
    socks = listening(pids)
    assert socks, "no listening socket found: the check would prove nothing"
    wide = [s for s in socks if s[2] != LOOPBACK]
    assert not wide, f"test cluster processes listen beyond {LOOPBACK}: {wide}"


class Cluster:
    """A dask scheduler and workers, subprocesses on 127.0.0.1 (comm and dashboard). Without
    a nanny (the default here) killing a worker's process kills the worker. Each worker runs
    in its own folder with its own NWS_SIZING_CACHE and without PYTHONPATH."""

    def __init__(self, tmp: Path, workers: int = 2, nanny: bool = False):
        self.tmp, self.nanny = tmp, nanny
        self.procs: list[subprocess.Popen] = []
        self.workers: dict[str, subprocess.Popen] = {}
        tmp.mkdir(parents=True, exist_ok=True)
        sched_file = tmp / "scheduler.json"
        self.log = open(tmp / "dask.log", "w")
        self.scheduler = subprocess.Popen(
            [str(BIN / "dask"), "scheduler", "--host", LOOPBACK, "--port", "0", "--dashboard-address",
             f"{LOOPBACK}:0", "--scheduler-file", str(sched_file)],
            stdout=self.log, stderr=subprocess.STDOUT, cwd=tmp, start_new_session=True)
        self.procs.append(self.scheduler)
        deadline = time.monotonic() + 60
        while not sched_file.exists() or not sched_file.read_text().strip():
            assert self.scheduler.poll() is None, "dask scheduler exited"
            assert time.monotonic() < deadline, "dask scheduler did not start"
            time.sleep(0.1)
        time.sleep(0.2)
        self.address = json.loads(sched_file.read_text())["address"]
        for i in range(workers):
            self.add_worker(f"w{i}")
        if workers:
            self.wait_for_workers(workers)
        assert_loopback_only([p.pid for p in self.procs])

    def add_worker(self, name: str) -> Path:
        folder = self.tmp / name
        (folder / "cache").mkdir(parents=True, exist_ok=True)
        env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
        env["NWS_SIZING_CACHE"] = str(folder / "cache")
        w = subprocess.Popen(
            [str(BIN / "dask"), "worker", self.address, "--nthreads", "1", "--host", LOOPBACK,
             "--dashboard-address", f"{LOOPBACK}:0", "--name", name, "--local-directory", str(folder / "dask"),
             *([] if self.nanny else ["--no-nanny"])],
            stdout=self.log, stderr=subprocess.STDOUT, cwd=folder, env=env, start_new_session=True)
        self.procs.append(w)
        self.workers[name] = w
        return folder

    def wait_for_workers(self, n: int):
        from distributed import Client

        with Client(self.address, timeout="60s") as c:
            c.wait_for_workers(n, timeout=60)

    def kill_workers(self):
        for w in self.workers.values():
            if w.poll() is None:
                os.kill(w.pid, signal.SIGKILL)
        for w in self.workers.values():
            w.wait(timeout=10)

    def cache(self, name: str) -> list[str]:
        """The entries of a worker's cache (its `tmp/` left out)."""
        root = self.tmp / name / "cache"
        return sorted(p.name for p in root.iterdir() if p.name != "tmp")

    def close(self):
        for p in reversed(self.procs):
            if p.poll() is None:
                try:
                    os.kill(p.pid, signal.SIGCONT)
                except ProcessLookupError:
                    pass
                p.terminate()
        for p in self.procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        self.log.close()


# ------------------------------------------------------------------------------ fixtures


@pytest.fixture(scope="module")
def work(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("sizing")
    (d / "cases.toml").write_text(CASES)
    (d / "kill.toml").write_text(KILL_CASES)
    return d


@pytest.fixture(scope="module")
def local_run(work, nws_case) -> Path:
    out = work / "local"
    p = size(nws_case, "--cases", work / "cases.toml", "--out", out, "--workers", 2)
    assert p.returncode == 0, p.stderr
    return out


@pytest.fixture(scope="module")
def kill_ref(work, nws_case) -> Path:
    """The kill cases run once, uninterrupted, on this machine: what every interrupted and
    resumed sweep of them must give, byte for byte."""
    out = work / "kill-local"
    p = size(nws_case, "--cases", work / "kill.toml", "--out", out)
    assert p.returncode == 0, p.stderr
    assert_each_once(read_cases_csv(out / "cases.csv"), N_KILL)
    return out


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    c = Cluster(tmp_path_factory.mktemp("dask"))
    yield c
    c.close()


# ------------------------------------------------------------------- local and Dask runs


def test_local_run_writes_every_case_once_and_the_plots(local_run):
    rows = read_cases_csv(local_run / "cases.csv")
    assert_each_once(rows, N_CASES)
    report = (local_run / "report.md").read_text()
    assert report.split("\n")[2].startswith("- **Actuator**: installed 53.0 cm², required ")
    for prefix in PNGS:
        files = [f for f in local_run.iterdir() if f.name.startswith(prefix)]
        assert len(files) == 1 and files[0].stat().st_size > 5000, prefix
    header = (local_run / "series" / "default.csv").read_text().split("\n", 1)[0]
    for name in ("steer_angle", "lateral_velocity", "yaw_rate", "slip_angle_nose", "lateral_force_nose",
                 "resistive_torque", "load_pressure", "flow_rate"):
        assert f"{name} [" in header, name
    assert sorted(r["id"] for r in records(local_run)) == [r["id"] for r in rows], "results.jsonl lacks cases"


def test_dask_run_gives_the_identical_report(local_run, work, nws_case, cluster):
    out = work / "dask"
    p = size(nws_case, "--cases", work / "cases.toml", "--out", out, "--scheduler", cluster.address,
             "--batch-size", 3)
    assert p.returncode == 0, p.stderr
    assert f"on the Dask cluster at {cluster.address} (2 workers, 2 threads)" in p.stderr, p.stderr
    assert_same_outputs(out, local_run, plots=True)
    for name in ("w0", "w1"):
        assert len(cluster.cache(name)) == 2, f"{name} did not cache nws-case and the FMU"


def test_second_sweep_sends_nothing_and_the_worker_cache_is_pruned(work, nws_case, cluster):
    """The scheduler and the workers hold this build after one sweep: the next sends nothing
    and fetches nothing. A worker whose cache lacks them fetches them, then keeps the 8 most
    recently used entries (docs/cluster.md)."""
    args = ("--cases", work / "cases.toml", "--scheduler", cluster.address, "--batch-size", 1, "--no-plots")
    p = size(nws_case, *args, "--out", work / "again-1")
    assert p.returncode == 0, p.stderr
    p = size(nws_case, *args, "--out", work / "again-2")
    assert p.returncode == 0, p.stderr
    assert "the scheduler holds nws-case and the FMU already; nothing sent" in p.stderr, p.stderr
    assert "2 workers ran batches; 0 fetched nws-case or the FMU from the scheduler, 2 had both cached" \
        in p.stderr, p.stderr
    # w0 loses this build and has 12 stale entries, used 1..12 days ago
    root = cluster.tmp / "w0" / "cache"
    real = cluster.cache("w0")
    for name in real:
        shutil.rmtree(root / name)
    now = time.time()
    for k in range(1, 13):
        (root / f"stale-{k:02d}").mkdir()
        (root / f"stale-{k:02d}" / "nws-case").write_bytes(b"old")
        os.utime(root / f"stale-{k:02d}", (now - k * 86400, now - k * 86400))
    p = size(nws_case, *args, "--out", work / "again-3")
    assert p.returncode == 0, p.stderr
    assert "2 workers ran batches; 1 fetched nws-case or the FMU from the scheduler, 1 had both cached" \
        in p.stderr, p.stderr
    # 8 kept: the two in use, and the 6 most recently used of the stale ones
    assert cluster.cache("w0") == sorted(real + [f"stale-{k:02d}" for k in range(1, 7)])
    assert_same_outputs(work / "again-3", work / "again-1")


def test_killed_worker_loses_and_duplicates_no_case(tmp_path, nws_case, work, kill_ref):
    """SIGKILL one of two workers after the first results arrive: Dask reruns its batches on
    the other; cases.csv has every case exactly once and equals a local run's."""
    c = Cluster(tmp_path / "cluster")
    out = tmp_path / "dask"
    try:
        code, err, done = size_acting(nws_case, "--cases", work / "kill.toml", "--out", out, "--scheduler",
                                      c.address, "--batch-size", 1, "--no-plots",
                                      act=lambda _: os.kill(c.workers["w0"].pid, signal.SIGKILL))
        assert code == 0, err
        assert done < N_KILL, "the worker was not killed mid-sweep"
        assert c.workers["w0"].wait(timeout=10) == -signal.SIGKILL
    finally:
        c.close()
    log = (tmp_path / "cluster" / "dask.log").read_text()
    assert re.search(r"Remove worker .*name: w0", log), "the scheduler did not see the worker die"
    assert_each_once(read_cases_csv(out / "cases.csv"), N_KILL)
    assert_same_outputs(out, kill_ref)


def test_every_worker_killed_and_new_ones_finish_the_sweep(tmp_path, nws_case, work, kill_ref):
    """SIGKILL both workers after the first batch, then start two new ones in new, empty
    folders: they fetch nws-case and the FMU from the scheduler and finish the sweep."""
    c = Cluster(tmp_path / "cluster")
    out = tmp_path / "dask"

    def replace_all(_):
        c.kill_workers()
        c.add_worker("new0")
        c.add_worker("new1")

    try:
        code, err, done = size_acting(nws_case, "--cases", work / "kill.toml", "--out", out, "--scheduler",
                                      c.address, "--batch-size", 1, "--no-plots", act=replace_all)
        assert code == 0, err
        assert done < N_KILL - 2, "the workers were not killed mid-sweep"
        assert all(c.workers[w].returncode == -signal.SIGKILL for w in ("w0", "w1"))
        assert_loopback_only([p.pid for p in c.procs])
    finally:
        c.close()
    assert "fetched nws-case or the FMU from the scheduler" in err
    for name in ("new0", "new1"):
        assert len(c.cache(name)) == 2, f"the new worker {name} has not fetched both files"
    assert len(records(out)) == N_KILL
    assert_same_outputs(out, kill_ref)


def test_lost_cluster_stops_naming_resume_and_resume_finishes(tmp_path, nws_case, work, kill_ref):
    """A one-worker cluster loses its worker and none comes: after --timeout the sweep stops
    with one line naming --resume; with a worker back, the resume gives the same bytes."""
    c = Cluster(tmp_path / "cluster", workers=1)
    out = tmp_path / "dask"
    try:
        code, err, done = size_acting(nws_case, "--cases", work / "kill.toml", "--out", out, "--scheduler",
                                      c.address, "--batch-size", 1, "--no-plots", "--timeout", 4,
                                      act=lambda _: c.kill_workers())
        assert code == 1, err
        line = assert_one_line_failure(err, "has had no workers for 4 s", f"scripts/size --resume {out}")
        kept = len(records(out))
        assert done <= kept < N_KILL and f"{kept} of {N_KILL} cases are kept" in line
        c.add_worker("w1")
        p = size(nws_case, "--resume", out, "--scheduler", c.address, "--no-plots")
        assert p.returncode == 0, p.stderr
        assert f"{kept} of {N_KILL} cases done, {N_KILL - kept} to run" in p.stderr
    finally:
        c.close()
    assert sorted(r["id"] for r in records(out)) == sorted(f"k/{i:03d}" for i in range(1, N_KILL + 1)), \
        "a case ran twice or not at all"
    assert_same_outputs(out, kill_ref)


def test_scheduler_killed_mid_sweep_then_resume_gives_the_same_bytes(tmp_path, nws_case, work, kill_ref):
    """SIGKILL of the scheduler after the first batch: one line naming --resume, the finished
    cases kept; a resume on a new cluster runs only the others, and report.md, cases.csv and the
    plots equal those of an uninterrupted run."""
    c = Cluster(tmp_path / "first")
    out = tmp_path / "dask"
    try:
        code, err, done = size_acting(nws_case, "--cases", work / "kill.toml", "--out", out, "--scheduler",
                                      c.address, "--batch-size", 1,
                                      act=lambda _: os.kill(c.scheduler.pid, signal.SIGKILL))
    finally:
        c.close()
    assert code == 1, err
    line = assert_one_line_failure(err, f"lost the connection to the Dask scheduler at {c.address}",
                                   f"run `scripts/size --resume {out} --scheduler ADDRESS`")
    kept = len(records(out))
    assert done <= kept < N_KILL and f"{kept} of {N_KILL} cases are kept" in line, (done, kept, line)
    c2 = Cluster(tmp_path / "second")
    try:
        p = size(nws_case, "--resume", out, "--scheduler", c2.address)
    finally:
        c2.close()
    assert p.returncode == 0, p.stderr
    assert f"resuming {out}: {kept} of {N_KILL} cases done, {N_KILL - kept} to run" in p.stderr
    assert len(records(out)) == N_KILL, "the resume ran cases that were done"
    assert_same_outputs(out, kill_ref, plots=True)


def test_frozen_scheduler_times_out_in_one_line(tmp_path, nws_case, work):
    """SIGSTOP of the scheduler: no progress for --timeout, then one line that says so."""
    c = Cluster(tmp_path / "cluster")
    out = tmp_path / "dask"
    try:
        t0 = time.monotonic()
        code, err, _ = size_acting(nws_case, "--cases", work / "kill.toml", "--out", out, "--scheduler",
                                   c.address, "--batch-size", 1, "--no-plots", "--timeout", 3,
                                   act=lambda _: os.kill(c.scheduler.pid, signal.SIGSTOP))
        took = time.monotonic() - t0
    finally:
        c.close()
    assert code == 1, err
    assert_one_line_failure(err, f"the Dask scheduler at {c.address} stopped answering",
                            "no batch finished for 3 s (--timeout)", "--resume")
    assert took < 60, f"took {took:.0f} s to give up"


def test_no_workers_or_no_scheduler_say_so_in_one_line(tmp_path, nws_case, work):
    cases = work / "kill.toml"
    c = Cluster(tmp_path / "cluster", workers=0)
    try:
        p = size(nws_case, "--cases", cases, "--out", tmp_path / "a", "--scheduler", c.address, "--timeout", 2)
    finally:
        c.close()
    assert p.returncode == 1
    assert_one_line_failure(p.stderr, f"the Dask scheduler at {c.address} has no workers (waited 2 s)",
                            f"dask worker {c.address}")
    assert "batches on the Dask cluster" not in p.stderr, "a banner for a cluster without workers"
    port = free_port()
    p = size(nws_case, "--cases", cases, "--out", tmp_path / "b", "--scheduler", f"tcp://{LOOPBACK}:{port}")
    assert p.returncode == 1
    assert_one_line_failure(p.stderr, f"nothing listens on port {port} of {LOOPBACK}")
    p = size(nws_case, "--cases", cases, "--out", tmp_path / "b", "--scheduler", f"tcp://{LOOPBACK}:{port}",
             "--verbose")
    assert p.returncode == 1 and "Traceback (most recent call last)" in p.stderr, "--verbose shows no traceback"
    p = size(nws_case, "--cases", cases, "--out", tmp_path / "c", "--scheduler", "tcp://host:port:8786")
    assert p.returncode == 1
    assert_one_line_failure(p.stderr, "is not a Dask scheduler address")
    assert not any((tmp_path / d).exists() for d in "abc"), "a failed connection wrote an output folder"


def test_workers_that_cannot_run_the_tasks_are_refused_by_name():
    """The task code travels by value (cloudpickle): a worker of another Python minor version
    or other dask/distributed/cloudpickle/msgpack versions, or not x86_64 Linux, is refused
    before any batch, naming the worker and what differs (docs/cluster.md)."""
    sys.path.insert(0, str(REPO / "scripts"))
    from sizing import cluster

    mine = {"host": {"python": "3.11.7.final.0", "OS": "Linux", "machine": "x86_64"},
            "packages": {"python": "3.11.7.final.0", "dask": "2026.8.0", "distributed": "2026.8.0",
                         "cloudpickle": "3.1.3", "msgpack": "1.2.4", "numpy": "2.4.6"}}

    class Client:
        def __init__(self, worker):
            self.worker = worker

        def get_versions(self, check=False):
            return {"client": mine, "scheduler": mine, "workers": {"tls://10.0.0.6:9000": self.worker}}

    def worker(host=None, **packages):
        return {"host": {**mine["host"], **(host or {})}, "packages": {**mine["packages"], **packages}}

    cluster.check_versions(Client(worker(python="3.11.9.final.0", numpy="1.26.0")))  # patch level, numpy: fine
    for w, words in (
        (worker(host={"python": "3.12.1.final.0"}), "worker tls://10.0.0.6:9000 runs Python 3.12, this machine 3.11"),
        (worker(cloudpickle="3.0.0"), "worker tls://10.0.0.6:9000 has cloudpickle 3.0.0, this machine 3.1.3"),
        (worker(distributed="2025.1.0"), "has distributed 2025.1.0"),
        (worker(host={"machine": "aarch64"}), "is Linux aarch64; nws-case and the FMU are built for x86_64 Linux"),
    ):
        with pytest.raises(cluster.ClusterError) as e:
            cluster.check_versions(Client(w))
        assert words in str(e.value), str(e.value)


def test_a_worker_that_cannot_execute_nws_case_says_why(tmp_path, monkeypatch):
    """nws-case in a cache that forbids executing it (a noexec mount looks the same to the
    worker: EACCES), or refused by the dynamic loader (an old glibc): the batch fails with
    words that name the cause (docs/cluster.md, "When it fails")."""
    sys.path.insert(0, str(REPO / "scripts"))
    from sizing import batch, worker

    monkeypatch.setenv("NWS_SIZING_CACHE", str(tmp_path))
    plain = write(tmp_path / "plain" / "nws-case", "#!/bin/sh\nexit 0\n")  # not executable
    with pytest.raises(batch.BatchError) as e:
        worker.check_runs(str(plain))
    assert "must be on a filesystem that allows executables (not mounted noexec)" in str(e.value)
    assert str(tmp_path) in str(e.value)
    loader = write(tmp_path / "old" / "nws-case",
                   "#!/bin/sh\necho \"nws-case: /lib/x86_64-linux-gnu/libc.so.6: version \\`GLIBC_2.99' not found\" >&2\n"
                   "exit 1\n")
    loader.chmod(0o755)
    with pytest.raises(batch.BatchError) as e:
        worker.check_runs(str(loader))
    assert "GLIBC_2.99' not found" in str(e.value) and "a glibc the binary accepts" in str(e.value)


def test_test_clusters_listen_on_loopback_only(tmp_path):
    """Every process of a test cluster (scheduler, nannies, workers) listens, and only on
    127.0.0.1: Dask's TCP has no authentication."""
    c = Cluster(tmp_path / "cluster", nanny=True)
    try:
        socks = listening([p.pid for p in c.procs])
        pids = {s[0] for s in socks}
        assert c.scheduler.pid in pids and all(w.pid in pids for w in c.workers.values()), socks
        for w in c.workers.values():  # each nanny's worker process (its spawn_main child)
            kids = psutil.Process(w.pid).children(recursive=True)
            spawned = [p for p in kids if any("spawn_main" in a for a in p.cmdline())]
            assert len(spawned) == 1 and spawned[0].pid in pids, "a nanny's worker process does not listen"
        assert sum(1 for s in socks if s[0] == c.scheduler.pid) >= 2, "the scheduler's dashboard is missing"
        assert_loopback_only([p.pid for p in c.procs])
    finally:
        c.close()


# ----------------------------------------------------------------- resume on this machine


def test_interrupted_local_sweep_keeps_its_cases(tmp_path, nws_case, work, kill_ref):
    """Ctrl-C (SIGINT) during a local sweep: the finished cases are kept and the resume gives
    the bytes of an uninterrupted run."""
    out = tmp_path / "out"
    code, err, done = size_acting(nws_case, "--cases", work / "kill.toml", "--out", out, "--workers", 1,
                                  "--batch-size", 1, "--no-plots", act=lambda p: p.send_signal(signal.SIGINT))
    assert code == 130, err
    line = assert_one_line_failure(err, "interrupted;", f"run `scripts/size --resume {out}`")
    kept = len(records(out))
    assert done <= kept < N_KILL and f"{kept} of {N_KILL} cases are kept" in line, (done, kept, line)
    p = size(nws_case, "--resume", out, "--no-plots")
    assert p.returncode == 0, p.stderr
    assert f"{kept} of {N_KILL} cases done, {N_KILL - kept} to run" in p.stderr
    assert len(records(out)) == N_KILL
    assert_same_outputs(out, kill_ref)


def test_resume_refuses_other_cases_or_another_fmu(tmp_path, nws_case):
    cases = write(tmp_path / "three.toml", "[[matrix]]\nname = \"t\"\nstop_time = 2.0\nvx = [1.0, 2.0, 3.0]\n")
    out = tmp_path / "out"
    p = size(nws_case, "--cases", cases, "--out", out, "--no-plots")
    assert p.returncode == 0, p.stderr
    before = (out / "results.jsonl").read_bytes()
    other = write(tmp_path / "other.toml", "[[matrix]]\nname = \"t\"\nstop_time = 2.0\nvx = [1.0, 2.5, 3.0, 4.0]\n")
    p = size(nws_case, "--resume", out, "--cases", other, "--no-plots")
    assert p.returncode == 1
    assert_one_line_failure(p.stderr, "cannot resume: the cases of other.toml are not those of the sweep",
                            "made from three.toml", "1 case not in the sweep (t/004)",
                            "t/002: case.inputs.vx 2.0 in the sweep, 2.5 now")
    header, rest = before.split(b"\n", 1)
    h = json.loads(header)
    for key, value, words in (
        ("fmu_guid", "{00000000-0000-0000-0000-000000000000}",
         ("holds a sweep of the FMU with guid {00000000-0000-0000-0000-000000000000}", "has guid {")),
        ("fmu_sha256", "0" * 64, ("another build of the FMU",)),
        ("nws_case_sha256", "0" * 64, ("another build of nws-case",)),
    ):
        edited = json.dumps({**h, key: value}).encode() + b"\n" + rest
        (out / "results.jsonl").write_bytes(edited)
        p = size(nws_case, "--resume", out, "--no-plots")
        assert p.returncode == 1
        assert_one_line_failure(p.stderr, "cannot resume", *words)
        assert (out / "results.jsonl").read_bytes() == edited, "a refused resume changed the results file"
    (out / "results.jsonl").write_bytes(before)
    p = size(nws_case, "--resume", out, "--cases", cases, "--no-plots")
    assert p.returncode == 0 and "3 of 3 cases done, 0 to run" in p.stderr, p.stderr


def test_damaged_results_file_keeps_complete_records_and_reruns_the_rest(tmp_path, nws_case, work, kill_ref):
    """A results file with a record whose number changed (its check fails), a garbage line
    and its last record cut in half: the other records are kept, the three cases run again,
    cases.csv is the uninterrupted one and report.md says what happened."""
    out = tmp_path / "out"
    shutil.copytree(kill_ref, out)
    lines = (out / "results.jsonl").read_bytes().split(b"\n")
    assert len(lines) == N_KILL + 2 and lines[-1] == b""
    lines[4] = re.sub(rb'"peak_load_pressure":(\d)', rb'"peak_load_pressure":9\1', lines[4], count=1)
    lines[7] = b'{"result": {"id": "k/0'
    text = b"\n".join(lines)
    (out / "results.jsonl").write_bytes(text[: len(text) - 1 - len(lines[-2]) // 2])
    p = size(nws_case, "--resume", out, "--no-plots")
    assert p.returncode == 0, p.stderr
    assert f"{N_KILL - 3} of {N_KILL} cases done, 3 to run" in p.stderr, p.stderr
    note = ("**Results file repaired.** A resume found 3 damaged records in `results.jsonl` (lines 5, 8 and "
            f"{N_KILL + 1}, the last one cut short) and dropped them: {N_KILL - 3} complete records were kept and "
            "the 3 cases without one were run again.")
    # the note follows the five opening lines and the paragraph naming the case file
    title, head, first, rest = (kill_ref / "report.md").read_text().split("\n\n", 3)
    assert first.startswith("Case file `kill.toml`")
    assert (out / "report.md").read_text() == f"{title}\n\n{head}\n\n{first}\n\n{note}\n\n{rest}"
    assert (out / "cases.csv").read_bytes() == (kill_ref / "cases.csv").read_bytes()
    ids = [r["id"] for r in records(out)]
    assert sorted(ids) == sorted(set(ids)) and len(ids) == N_KILL


# -------------------------------------------------------------- docs/cluster.md, by its letter


def recipe_blocks(text: str) -> dict[str, str]:
    """The shell blocks of docs/cluster.md marked `<!-- recipe:NAME -->`."""
    return dict(re.findall(r"<!-- recipe:([a-z-]+) -->\n```sh\n(.*?)```", text, re.S))


def test_cluster_recipe_of_the_docs(tmp_path, nws_case):
    """docs/cluster.md on 127.0.0.1: its certificate, configuration, scheduler, worker, sweep
    and resume blocks, run as written, with its settings at loopback values. Each machine is a
    home folder of its own (the workers' caches are in theirs); the default sweep over TLS
    equals a local one; a client without a certificate is refused."""
    blocks = recipe_blocks((REPO / "docs" / "cluster.md").read_text())
    assert list(blocks) == ["certificates", "configuration", "scheduler", "worker", "sweep", "resume"]
    certs, out = tmp_path / "certs", tmp_path / "client-out"
    port = free_port()
    settings = dict(SCHEDULER_HOST=LOOPBACK, SCHEDULER_PORT=str(port), WORKER_HOST=LOOPBACK, WORKER_PORTS="0",
                    NANNY_PORTS="0", CERTS=str(certs), OUT=str(out))
    base = {k: v for k, v in env_for(nws_case).items() if not k.startswith("DASK_")}

    def machine(name: str) -> dict:
        home = tmp_path / name
        home.mkdir()
        (home / "nws-venv").symlink_to(REPO / ".venv")
        env = {**base, **settings, "HOME": str(home)}
        if name != "client":
            env.pop("PYTHONPATH")
        subprocess.run(["bash", "-euc", blocks["configuration"]], env=env, check=True, cwd=home)
        return env

    subprocess.run(["bash", "-euc", blocks["certificates"]], env={**base, **settings}, check=True, cwd=tmp_path,
                   capture_output=True)
    procs, logs = [], []

    def start(block: str, env: dict, cwd: Path):
        logs.append(open(cwd / "dask.log", "w"))
        procs.append(subprocess.Popen(["bash", "-euc", blocks[block]], env=env, cwd=cwd,
                                      stdout=logs[-1], stderr=subprocess.STDOUT, start_new_session=True))

    try:
        start("scheduler", machine("scheduler"), tmp_path / "scheduler")
        for name in ("worker-a", "worker-b"):
            start("worker", machine(name), tmp_path / name)
        client = machine("client")
        from distributed import Client
        from distributed.security import Security

        tls = Security(tls_ca_file=str(certs / "ca.pem"), tls_client_cert=str(certs / "cert.pem"),
                       tls_client_key=str(certs / "key.pem"), require_encryption=True)
        address = f"tls://{LOOPBACK}:{port}"
        deadline = time.monotonic() + 60
        while True:
            try:
                with Client(address, security=tls, timeout="5s") as c:
                    c.wait_for_workers(2, timeout=60)
                    break
            except OSError:
                assert time.monotonic() < deadline, "the recipe's scheduler did not start"
                time.sleep(0.5)
        assert_loopback_only([p.pid for p in procs])
        no_cert = Security(tls_ca_file=str(certs / "ca.pem"), require_encryption=True)
        with pytest.raises(Exception):
            Client(address, security=no_cert, timeout="3s").close()
        p = subprocess.run(["bash", "-euc", blocks["sweep"]], env=client, cwd=REPO, capture_output=True, text=True,
                           timeout=600)
        assert p.returncode == 0, p.stderr
        threads = 2 * len(os.sched_getaffinity(0))  # two workers of $(nproc) threads
        assert f"on the Dask cluster at {address} (2 workers, {threads} threads)" in p.stderr, p.stderr
        for name in ("worker-a", "worker-b"):
            cache = tmp_path / name / ".cache" / "nws-sizing"
            assert len([d for d in cache.iterdir() if d.name != "tmp"]) == 2, f"{name} cached nothing"
        # the resume block, on a results file cut to its first 300 records
        lines = (out / "results.jsonl").read_text().splitlines(keepends=True)
        (out / "results.jsonl").write_text("".join(lines[:301]))
        p = subprocess.run(["bash", "-euc", blocks["resume"]], env=client, cwd=REPO, capture_output=True, text=True,
                           timeout=600)
        assert p.returncode == 0, p.stderr
        assert f"300 of {len(lines) - 1} cases done, {len(lines) - 301} to run" in p.stderr, p.stderr
    finally:
        for pr in procs:
            os.killpg(pr.pid, signal.SIGTERM)
        for pr in procs:
            try:
                pr.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(pr.pid, signal.SIGKILL)
        for f in logs:
            f.close()
    local = tmp_path / "local"
    p = size(nws_case, "--out", local)
    assert p.returncode == 0, p.stderr
    assert_same_outputs(out, local, plots=True)


# ------------------------------------------------------------------- reproducible builds


def test_fmu_builds_are_reproducible(tmp_path):
    """scripts/build-fmu twice from this tree, the second from scratch in a new target folder:
    byte-identical .fmu and .ssp files, so that scripts/size (which rebuilds the FMU at every
    run) sends nothing again and --resume finds the FMU of its sweep. generationDateAndTime is
    the last commit's time; SOURCE_DATE_EPOCH changes it and nothing else, not the guid."""
    names = ("NoseWheelSteering.fmu", "PilotCommand.fmu", "PilotNoseWheel.ssp",
             "fmi3/NoseWheelSteering.fmu", "fmi3/PilotCommand.fmu", "fmi3/PilotNoseWheel.ssp")
    env = {k: v for k, v in os.environ.items() if k != "SOURCE_DATE_EPOCH"}

    def build(folder: Path, **extra):
        subprocess.run(["bash", "scripts/build-fmu", str(folder / names[0]), str(folder / names[1])], cwd=REPO,
                       env={**env, **extra}, check=True, capture_output=True, timeout=1800)
        return {n: (folder / n).read_bytes() for n in names}

    a = build(tmp_path / "a")
    b = build(tmp_path / "b", CARGO_TARGET_DIR=str(tmp_path / "target"))
    for n in names:
        assert a[n] == b[n], f"{n} differs between two builds of the same tree"
    import io
    import zipfile

    def xml(fmu: bytes) -> str:
        return zipfile.ZipFile(io.BytesIO(fmu)).read("modelDescription.xml").decode()

    commit = int(subprocess.run(["git", "log", "-1", "--format=%ct"], cwd=REPO, capture_output=True, text=True,
                                check=True).stdout)
    stamp = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime(commit))
    assert f'generationDateAndTime="{stamp}"' in xml(a[names[0]])
    c = build(tmp_path / "c", SOURCE_DATE_EPOCH="951782400")
    assert xml(c[names[0]]) == xml(a[names[0]]).replace(stamp, "2000-02-29T00:00:00Z")
    with zipfile.ZipFile(io.BytesIO(a[names[0]])) as za, zipfile.ZipFile(io.BytesIO(c[names[0]])) as zc:
        assert [i.filename for i in za.infolist()] == [i.filename for i in zc.infolist()]
        assert all(i.date_time == (1980, 1, 1, 0, 0, 0) for i in za.infolist())
        so = [n for n in za.namelist() if n.endswith(".so")]
        assert so and za.read(so[0]) == zc.read(so[0])


# ----------------------------------------------------------------------------- bad input

GOOD_TOML = """\
[[case]]
id = "a"
vx = 1.0

[[matrix]]
name = "m"
handwheel_cmd = { kind = "step", t0 = 1.0, value_deg = [5.0, 10.0] }
"""


@pytest.mark.parametrize(
    "text, line, field, words",
    [
        (GOOD_TOML + "kpp = 1.0\n", 8, "kpp", "unknown parameter name"),
        (GOOD_TOML + 'kp = "abc"\n', 8, "kp", "not numeric"),
        (GOOD_TOML + "vx = [1.0, 2.0, -1.0]\n", 8, "vx", "below the minimum"),
        (GOOD_TOML + "steering_mode = 3\n", 8, "steering_mode", "above the maximum"),
        (GOOD_TOML + "steering_mode = 1.5\n", 8, "steering_mode", "not an integer"),
        (GOOD_TOML.replace("value_deg = [5.0, 10.0]", 'value_deg = [5.0, "x"]'), 7,
         "handwheel_cmd.value_deg", "not numeric"),
        (GOOD_TOML.replace("vx = 1.0", "vx = 1.0\npeak_flow_rate = 1.0"), 4, "peak_flow_rate", "not settable"),
        (GOOD_TOML.replace("vx = 1.0", "vx = 1.0\nmass = 0.0"), 4, "mass", "at or below its min 0"),
    ],
    ids=["unknown-name", "non-numeric", "below-min", "above-max", "not-integer", "non-numeric-in-program",
         "output", "fmu-refuses"],
)
def test_bad_toml_is_refused_before_any_simulation(tmp_path, nws_case, text, line, field, words):
    check_refused(tmp_path, nws_case, "bad.toml", text, line, field, words)


@pytest.mark.parametrize(
    "text, line, field, words",
    [
        ("id,vx,kpp\na,1.0,2\n", 2, "kpp", "unknown parameter name"),
        ("id,vx,kp\na,1.0,2e6\nb,fast,1e6\n", 3, "vx", "not numeric"),
        ("id,vx,handwheel_cmd.kind,handwheel_cmd.t0,handwheel_cmd.value_deg\n"
         "a,1.0,step,1.0,5\nb,1.0,step,1.0,5\nc,-2,step,1.0,5\n", 4, "vx", "below the minimum"),
        ("id,steering_mode\na,1\nb,7\n", 3, "steering_mode", "above the maximum"),
    ],
    ids=["unknown-name", "non-numeric", "below-min", "above-max"],
)
def test_bad_csv_is_refused_before_any_simulation(tmp_path, nws_case, text, line, field, words):
    check_refused(tmp_path, nws_case, "bad.csv", text, line, field, words)


def check_refused(tmp_path, nws_case, name, text, line, field, words):
    (tmp_path / name).write_text(text)
    # a wrapper that records every nws-case invocation: only --describe and --check may have run
    log = tmp_path / "calls.log"
    wrapper = tmp_path / "nws-case-wrapper"
    wrapper.write_text(f'#!/bin/sh\necho "$*" >> "{log}"\nexec "{nws_case}" "$@"\n')
    wrapper.chmod(wrapper.stat().st_mode | stat.S_IEXEC)
    out = tmp_path / "out"
    p = size(wrapper, "--cases", tmp_path / name, "--out", out)
    assert p.returncode == 2, p.stderr
    assert f"{name}:{line}: field " in p.stderr, p.stderr
    assert re.search(rf"field \S*{re.escape(field)}\b", p.stderr), p.stderr
    assert words in p.stderr, p.stderr
    assert not out.exists(), "outputs written for a refused case file"
    calls = log.read_text().splitlines() if log.exists() else []
    assert calls and all(c.endswith(("--check", "--describe")) for c in calls), calls


def test_nws_case_gives_a_ramp_its_rate(tmp_path, nws_case, fmu_dir, model_description):
    """A ramp input is continuous (docs/sizing.md, Case files): nws-case sets its value at each
    communication point and its rate over the coming step (fmi2SetRealInputDerivatives, the
    chord where the ramp starts or ends). The same ramp driven through FMPy's FMU2Slave, value
    and rate at every point, gives the same steer angle at every point; the ramp held over each
    step (a staircase) lags it by about half a step's worth of command."""
    from fmpy.fmi2 import FMU2Slave

    h, t0, rate, value, stop = 1e-3, 0.5, math.radians(10.0), math.radians(3.0), 1.5
    n = round(stop / h)
    case = {"id": "ramp", "stop_time": stop, "step": h,
            "inputs": {"handwheel_cmd": {"kind": "ramp", "t0": t0, "value": value, "rate": rate}}}
    series = tmp_path / "ramp.csv"
    p = subprocess.run([str(nws_case), "--fmu", str(fmu_path()), "--series", str(series)],
                       input=json.dumps(case) + "\n", capture_output=True, text=True, timeout=60)
    assert p.returncode == 0, p.stderr
    with series.open() as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == n + 1
    runner = [float(r["steer_angle [rad]"]) for r in rows]

    def ramp(t):
        return 0.0 if t + 1e-6 * h < t0 else min(rate * (t - t0), value)

    vrs = {v.name: v.valueReference for v in model_description.modelVariables}

    def fmpy_run(with_rate: bool) -> list[float]:
        s = FMU2Slave(guid=model_description.guid, unzipDirectory=fmu_dir,
                      modelIdentifier=model_description.coSimulation.modelIdentifier,
                      instanceName="ramp")
        s.instantiate()
        s.setupExperiment(startTime=0.0, stopTime=stop)
        s.enterInitializationMode()
        s.exitInitializationMode()
        out = [s.getReal([vrs["steer_angle"]])[0]]
        for k in range(n):
            t = k * h
            s.setReal([vrs["handwheel_cmd"]], [ramp(t)])
            if with_rate:
                s.setRealInputDerivatives([vrs["handwheel_cmd"]], [1], [(ramp(t + h) - ramp(t)) / h])
            s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            out.append(s.getReal([vrs["steer_angle"]])[0])
        s.terminate()
        s.freeInstance()
        return out

    smooth, staircase = fmpy_run(True), fmpy_run(False)
    assert max(abs(a - b) for a, b in zip(runner, smooth)) <= 1e-12
    # Half a step of a 10°/s command is 8.7e-5 rad; the wheel, which follows the command,
    # shows it.
    assert max(abs(a - b) for a, b in zip(staircase, smooth)) > 1e-5
    assert abs(runner[-1] - value) < math.radians(0.1)


def diagnostics(stderr: str) -> list[dict]:
    """nws-case's diagnostics: every stderr line must be one JSON object."""
    return [json.loads(line) for line in stderr.splitlines() if line.strip()]


def test_nws_case_refuses_bad_cases_by_id_and_field(nws_case):
    good = {"id": "ok", "inputs": {"vx": 1.0}}
    for bad, field in [
        ({"id": "c1", "parameters": {"nope": 1.0}}, "parameters.nope"),
        ({"id": "c2", "parameters": {"kp": "1e6"}}, "parameters.kp"),
        ({"id": "c3", "inputs": {"vx": -0.5}}, "inputs.vx"),
        ({"id": "c4", "inputs": {"handwheel_cmd": {"kind": "jump", "t0": 1}}}, "inputs.handwheel_cmd.kind"),
        ({"id": "c5", "inputs": {"fault": 1}}, "inputs.fault"),
    ]:
        text = json.dumps(good) + "\n" + json.dumps(bad) + "\n"
        p = subprocess.run([str(nws_case), "--fmu", str(fmu_path())], input=text, capture_output=True,
                           text=True, timeout=60)
        assert p.returncode == 2, p.stderr
        assert p.stdout == "", "a case ran although a later one is invalid"
        d = diagnostics(p.stderr)
        assert [(x["error"], x["line"], x["id"], x["field"]) for x in d] == [("invalid case", 2, bad["id"], field)], d


def test_nws_case_reports_every_error_in_one_run(nws_case):
    """Three bad fields in two cases, one FMU refusal and a duplicate id: five diagnostics,
    each naming its input line and field, from one run."""
    lines = [
        {"id": "a", "parameters": {"kpp": 1.0, "mass": 0.0}, "inputs": {"vx": -1.0}},
        {"id": "b", "stop_time": 1.0005, "inputs": {"steering_mode": 1.5}},
        {"id": "a", "inputs": {"vx": 1.0}},
    ]
    p = subprocess.run([str(nws_case), "--fmu", str(fmu_path()), "--check"],
                       input="".join(json.dumps(x) + "\n" for x in lines), capture_output=True, text=True,
                       timeout=60)
    assert p.returncode == 2 and p.stdout == ""
    got = sorted((x["line"], x["field"]) for x in diagnostics(p.stderr))
    assert got == [(1, "inputs.vx"), (1, "parameters.kpp"), (1, "parameters.mass"), (2, "inputs.steering_mode"),
                   (2, "stop_time"), (3, "id")], p.stderr
    dup = next(x for x in diagnostics(p.stderr) if x["field"] == "id")
    assert dup["other_line"] == 1


def test_every_error_of_a_case_file_in_one_run(tmp_path, nws_case):
    text = GOOD_TOML + "kpp = 1.0\nvx = [1.0, -1.0]\nlimit_torque = 1\n"
    p = size(nws_case, "--cases", write(tmp_path / "bad.toml", text), "--out", tmp_path / "out")
    assert p.returncode == 2, p.stderr
    for line, field in ((8, "kpp"), (9, "vx"), (10, "limit_torque")):
        assert f"bad.toml:{line}: field matrix[1].{field}: " in p.stderr, p.stderr
    assert "3 errors; nothing was simulated" in p.stderr
    assert "(cases m/002, m/004)" in p.stderr, "the refusal of two matrix cases is said once, naming both"


def test_errors_of_the_file_structure_do_not_hide_the_others(tmp_path, nws_case):
    """A case without an id, a matrix with a bad name and one with an empty axis, a program
    with a value given twice: each is named, and the fields the validator checks in those
    same cases (an unknown name, values out of range) are named too, in one run."""
    text = """\
[[case]]
vx = 1.0
kpp = 2.0

[[case]]
id = "c"
handwheel_cmd = { kind = "step", t0 = 1.0, value_deg = 5.0, value = 0.1 }

[[matrix]]
name = "bad name"
vx = -1.0

[[matrix]]
name = "n"
vx = []
mass = -1.0
"""
    p = size(nws_case, "--cases", write(tmp_path / "bad.toml", text), "--out", tmp_path / "out")
    assert p.returncode == 2, p.stderr
    for where in ("bad.toml:1: field case[1].id: every [[case]] needs an id",
                  "bad.toml:3: field case[1].kpp: unknown parameter name",
                  "bad.toml:7: field case[2].handwheel_cmd.value: value is given twice (case c)",
                  "bad.toml:10: field matrix[1].name: every [[matrix]] needs a name",
                  "bad.toml:11: field matrix[1].vx: -1.0 is below the minimum 0",
                  "bad.toml:15: field matrix[2].vx: an empty list gives no case",
                  "bad.toml:16: field matrix[2].mass: -1.0 is below the minimum 0"):
        assert where in p.stderr, (where, p.stderr)
    assert "7 errors; nothing was simulated" in p.stderr, p.stderr
    assert not (tmp_path / "out").exists()


def test_case_files_shipped_are_valid(nws_case):
    p = subprocess.run(["bash", str(REPO / "scripts" / "size"), "--check"], env=env_for(nws_case),
                       capture_output=True, text=True, timeout=300, cwd=REPO)
    assert p.returncode == 0, p.stderr
    assert re.search(r"size: \d+ cases in default.toml are valid", p.stderr), p.stderr
    p = size(nws_case, "--check", "--cases", REPO / "scripts" / "cases" / "sweep-10k.toml")
    assert p.returncode == 0, p.stderr
    assert "10000 cases in sweep-10k.toml are valid" in p.stderr, p.stderr


# -------------------------------------------------------------------------------- physics


def test_default_case_matches_the_closed_forms(local_run, model_description):
    start = {v.name: float(v.start) for v in model_description.modelVariables
             if v.causality == "parameter" and v.type == "Real"}
    row = next(r for r in read_cases_csv(local_run / "cases.csv") if r["id"] == "default")
    torque = float(row["peak_applied_torque"])
    area = float(row["required_piston_area"])
    flow = float(row["peak_flow_rate"])
    assert float(row["system_pressure"]) == start["system_pressure"]
    assert float(row["pinion_radius"]) == start["pinion_radius"]
    want_area = torque / (start["system_pressure"] * start["pinion_radius"])
    assert math.isclose(area, want_area, rel_tol=1e-9), (area, want_area)
    want_flow = (start["actuator_volume"] / (4 * start["bulk_modulus"]) * start["kp"] * start["max_steer_rate"]
                 / (start["piston_area"] * start["pinion_radius"]))
    assert math.isclose(flow, want_flow, rel_tol=1e-9), (flow, want_flow)
    # the runner's engaged-flow sample sees the same instant
    assert math.isclose(float(row["peak_flow_engaged"]), want_flow, rel_tol=1e-9)


def test_governing_cases_are_the_largest_in_cases_csv(local_run):
    """The headline's governing cases: the largest required area among the cases that are
    neither outside the model's validity (by the FMU's flags, or a standstill without the scrub
    model) nor clamped by the area (limit_torque's pressure_limited); the largest
    peak_supply_flow among those neither invalid nor bound by a supply_flow_limit. Checked
    from cases.csv's own flags."""
    rows = [r for r in read_cases_csv(local_run / "cases.csv") if not r["error"]]
    report = (local_run / "report.md").read_text()
    for r in rows:
        flagged = r["ever_slip_beyond_linear"] == "true" or r["ever_above_critical_speed"] == "true"
        assert (r["outside_model_validity"] != "") >= flagged, r["id"]
        assert (r["circular_area"] != "") == (r["ever_pressure_limited"] == "true"), r["id"]
        assert (r["circular_flow"] != "") == (r["ever_flow_limited"] == "true"), r["id"]
    area = [r for r in rows if not r["outside_model_validity"] and not r["circular_area"]]
    flow = [r for r in rows if not r["outside_model_validity"] and not r["circular_flow"]]
    assert 0 < len(area) < len(rows) and any(r["circular_area"] for r in rows), "the matrix should exclude some"

    def governing(rs, key):
        best = max(float(r[key]) for r in rs)
        return min(r["id"] for r in rs if float(r[key]) == best)

    m = re.search(r"\| peak load pressure \| [\d.]+ bar \| `([^`]+)` \|", report)
    assert m and m.group(1) == governing(rows, "peak_load_pressure"), report
    m = re.search(r"- \*\*Governing cases\*\*: area `([^`]+)` .*; pump flow `([^`]+)`", report)
    assert m and m.group(1) == governing(area, "required_piston_area"), report
    assert m.group(2) == governing(flow, "peak_supply_flow")
    gov = next(r for r in rows if r["id"] == m.group(1))
    assert f"required {float(gov['required_piston_area']) * 1e4:.3f} cm²" in report.split("\n")[2]
    # the pump flow is labelled with its steady-motion flow beside the peak
    q = next(r for r in rows if r["id"] == m.group(2))
    line = report.split("\n")[3]
    assert f"{float(q['peak_supply_flow']) * 6e4:.3f} L/min" in line
    assert f"steady-motion flow (`supply_flow` 10 ms or more after an input change) is " \
           f"{float(q['settled_supply_flow']) * 6e4:.3f} L/min" in line


def test_steady_motion_flow_of_the_default_case_by_hand(local_run, model_description):
    """Model 0's default case: on the 20°/s ramp the wheel turns at max_steer_rate, the PID
    holds the tyre and spring torque, and the flow is the piston's plus the compression of the
    rising pressure: Q = A r w + C (k + k_r) w / (A r), k_r = nose_wheels (sas_nw + caster_length
    cs_nw) times the slip per steer angle, which at 3 m/s is nearly 1 (the aircraft has hardly
    yawed during the quarter second of the ramp). Between the ramp's flow with k_r = 0 and with
    the full k_r; and well below the compressibility spike at the step."""
    s = {v.name: float(v.start) for v in model_description.modelVariables
         if v.causality == "parameter" and v.type in ("Real", "Integer")}
    row = next(r for r in read_cases_csv(local_run / "cases.csv") if r["id"] == "default")
    x = s["piston_area"] * s["pinion_radius"]
    c = s["actuator_volume"] / (4 * s["bulk_modulus"])
    w = s["max_steer_rate"]
    k_r = s["nose_wheels"] * (s["sas_nw"] + s["caster_length"] * s["cs_nw"])
    low, high = x * w + c * s["load_stiffness"] * w / x, x * w + c * (s["load_stiffness"] + k_r) * w / x
    steady = float(row["settled_supply_flow"])
    assert low < steady <= high * 1.01, (low, steady, high)
    assert float(row["peak_supply_flow"]) > 1.2 * steady
