"""A campaign's run: its episodes as Dask tasks, a window of them in flight, their rows written by
this client (the one writer) a batch per transaction."""

from __future__ import annotations

import logging
import os
import signal
import socket
import sys
import time
import warnings
from typing import Dict, List, Optional, TextIO, Tuple

from . import episode, spec
from .store import Store

_campaigns: Dict[str, spec.Campaign] = {}


def episodes_task(file: str, text: str, digest: str, numbers: List[int]) -> Tuple[List[Dict], float, float, str]:
    """What a worker runs: a chunk of episodes of the campaign of this text (read once per worker, its
    robots and meshes cached there too): their rows, the seconds and CPU seconds spent on them, and
    which worker process ran them (host:pid)."""
    started, cpu = time.perf_counter(), time.thread_time()
    if digest not in _campaigns:
        _campaigns[digest] = spec.load(file, text)
    rows = [row for e in numbers for row in episode.run(_campaigns[digest], e)]
    return rows, time.perf_counter() - started, time.thread_time() - cpu, f"{socket.gethostname()}:{os.getpid()}"


def chunk_size(todo: int, workers: int, batch: int) -> int:
    """Episodes per task: enough that Dask's cost per task (the scheduler's round trip, the rows'
    pickling) is shared by several episodes, few enough that every worker gets about 4 tasks and
    that a lost worker costs little; never more than a batch."""
    return max(1, min(batch, MAX_CHUNK, -(-todo // (4 * max(workers, 1)))))


MAX_CHUNK = 16


class Progress:
    """Episodes done, the rate and the time left, on one line of a terminal (or nothing)."""

    def __init__(self, total: int, already: int, stream: Optional[TextIO]):
        self.total, self.already, self.done = total, already, 0
        self.stream, self.start, self.shown = stream, time.monotonic(), 0.0

    def add(self, n: int) -> None:
        self.done += n
        now = time.monotonic()
        if self.stream is None or now - self.shown < 0.5:
            return
        self.shown = now
        rate = self.done / max(now - self.start, 1e-9)
        left = (self.total - self.already - self.done) / rate if rate > 0 else float("inf")
        self.stream.write(f"\r{self.already + self.done}/{self.total} episodes, {rate:.1f}/s, {left:.0f} s left   ")
        self.stream.flush()

    def end(self) -> None:
        if self.stream is not None and self.shown:
            self.stream.write("\n")


def _worker_environment() -> Dict[str, object]:
    """The environment Dask's nanny gives the workers it spawns, without its MALLOC_TRIM_THRESHOLD_
    of 64 KiB: with it glibc gives memory back on nearly every free of a worker's task thread, and
    an episode took 1.7 times the CPU it takes in one process (77 ms against 45 ms: README, Campaigns)."""
    import dask

    environ = dict(dask.config.get("distributed.nanny.pre-spawn-environ", {}))
    environ.pop("MALLOC_TRIM_THRESHOLD_", None)
    return environ


def _client(workers: Optional[int], scheduler: Optional[str]):
    import dask
    from distributed import Client, LocalCluster

    logging.getLogger("distributed").setLevel(logging.ERROR)
    if scheduler:
        try:
            return Client(scheduler, timeout=20), None
        except (OSError, TimeoutError, ValueError) as e:
            raise spec.InputError(f"--scheduler {scheduler}: no Dask scheduler answers there ({e})") from None
    # The scheduler's HTTP server (no dashboard) takes port 8787 or, when another campaign has it,
    # another one: not a thing to warn a user about. The workers ignore Ctrl-C (SIGINT, inherited
    # across their spawn): the client stops them, and only it says so.
    warnings.filterwarnings("ignore", message="Port 8787 is already in use", category=UserWarning)
    handler = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        with dask.config.set({"distributed.nanny.pre-spawn-environ": _worker_environment()}):  # read by each nanny
            cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1, processes=True,
                                   dashboard_address=None, silence_logs=logging.ERROR)
    finally:
        signal.signal(signal.SIGINT, handler)
    return Client(cluster), cluster


WORKERS_PER_CORE = 4


def max_local_workers() -> int:
    """The most workers a LocalCluster may have here: four a core. They are processes of this
    machine, each with its own Python and irk (about 100 MB); past the cores they only share them,
    and a mistyped count (--workers 1000) would fill the memory."""
    return WORKERS_PER_CORE * (os.cpu_count() or 1)


def worker_range() -> str:
    """The words of the range of --workers on this machine, for its errors."""
    return f"[1, {max_local_workers()}] ({WORKERS_PER_CORE} a core of this machine's {os.cpu_count() or 1})"


def check_workers(workers: Optional[int]) -> None:
    """--workers of a LocalCluster (None: one a core): a whole number in [1, max_local_workers()]."""
    if workers is not None and not 1 <= workers <= max_local_workers():
        raise spec.InputError(f"--workers: expected a whole number in {worker_range()}, got {workers}")


def run(file: str, output: str, *, workers: Optional[int] = None, scheduler: Optional[str] = None,
        progress: Optional[bool] = None, out: TextIO = sys.stdout) -> Dict[str, float]:
    """Runs (or resumes) the campaign of file into the database output. Returns what it did."""
    campaign = spec.load(file)
    check_workers(workers)
    episode.check(campaign)
    meta = {"name": campaign.name, "file": campaign.file, "text": campaign.text, "digest": campaign.digest,
            "schema": "irk campaign 1"}
    created = not os.path.exists(output)
    store = Store.writer(output, meta)
    try:
        return _run(campaign, store, workers, scheduler,
                    sys.stderr if (progress if progress is not None else sys.stderr.isatty()) else None, out)
    except spec.InputError:
        if created and not store.done():  # a scheduler that does not answer: the new, empty database goes
            store.close()
            os.unlink(output)
        raise
    finally:
        store.close()


def _run(campaign, store, workers, scheduler, stream, out) -> Dict[str, float]:
    from distributed import as_completed

    done = store.done()
    todo = [e for e in range(campaign.total) if e not in done]
    progress = Progress(campaign.total, len(done), stream)
    started = time.monotonic()
    written = 0
    cluster_seconds = 0.0
    in_task = in_task_cpu = 0.0
    workers_seen = 0
    last: Dict[str, float] = {}  # each worker's last result's arrival, on this client's clock
    if todo:
        client, cluster = _client(workers, scheduler)
        cluster_seconds = time.monotonic() - started
        try:
            workers_seen = len(client.scheduler_info()["workers"])
            size = chunk_size(len(todo), workers_seen, campaign.batch)
            chunks = iter([todo[i:i + size] for i in range(0, len(todo), size)])
            submit = lambda c: client.submit(episodes_task, campaign.file, campaign.text, campaign.digest, c,
                                             key=f"irk-episodes-{campaign.digest[:12]}-{c[0]}-{c[-1]}", pure=False)
            queue = as_completed([submit(c) for _, c in zip(range(2 * workers_seen + 1), chunks)])
            batch = []
            for future in queue:
                rows, seconds, cpu, worker = future.result()
                last[worker] = time.monotonic()
                future.release()
                in_task += seconds
                in_task_cpu += cpu
                batch.extend(rows)
                nxt = next(chunks, None)
                if nxt is not None:
                    queue.add(submit(nxt))
                if len({r["episode"] for r in batch}) >= campaign.batch:
                    written += _commit(store, batch, campaign, progress)
                    batch = []
            written += _commit(store, batch, campaign, progress)
        finally:
            progress.end()
            client.close()
            if cluster is not None:
                cluster.close()
    seconds = time.monotonic() - started
    ran = len(todo)
    running = seconds - cluster_seconds
    overhead = (workers_seen * running - in_task) / ran if ran else 0.0
    drain = _drain(last, workers_seen, started + cluster_seconds) / ran if ran else 0.0
    out.write(f"campaign {campaign.name}: {ran} episodes run ({len(done)} were in the database), "
              f"{campaign.total} in all, {seconds:.1f} s ({cluster_seconds:.1f} s of them starting the cluster), "
              f"{ran / running if running > 0 else 0:.2f} episodes/s; in the tasks {in_task:.1f} s, "
              f"the rest {1000 * overhead:.1f} ms per episode of a worker's time "
              f"({1000 * drain:.1f} ms of it waiting for the last chunks) -> {store.path}\n")
    return {"episodes": campaign.total, "ran": ran, "rows_written": written, "seconds": seconds,
            "cluster_seconds": cluster_seconds, "in_task_seconds": in_task, "in_task_cpu_seconds": in_task_cpu,
            "workers": workers_seen,
            "overhead_per_episode": overhead, "drain_per_episode": drain}


def _drain(last: Dict[str, float], workers: int, running_since: float) -> float:
    """The workers' idle time at the end: each from its last result to the last of all (a worker that
    ran no chunk, the whole time the chunks ran), on this client's clock."""
    if not last:
        return 0.0
    end = max(last.values())
    return sum(end - t for t in last.values()) + max(0, workers - len(last)) * (end - running_since)


def _commit(store: Store, batch, campaign, progress: Progress) -> int:
    if not batch:
        return 0
    new = store.insert(batch, campaign.cells)
    progress.add(len({r["episode"] for r in batch}))
    return new


def serial(file: str, count: Optional[int] = None) -> Dict[str, float]:
    """The first count episodes of a campaign run one after another in this process, without Dask
    or the database: the baseline of the Dask overhead per episode (README, Campaigns)."""
    campaign = spec.load(file)
    count = campaign.total if count is None else min(count, campaign.total)
    started = time.monotonic()
    for e in range(count):
        episode.run(campaign, e)
    seconds = time.monotonic() - started
    return {"episodes": count, "seconds": seconds, "episodes_per_second": count / seconds}
