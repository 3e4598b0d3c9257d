"""A campaign's run: its episodes as Dask tasks, a window of them in flight, their rows written by
this client (the one writer) a batch per transaction."""

from __future__ import annotations

import logging
import os
import sys
import time
from typing import Dict, Optional, TextIO

from . import episode, spec
from .store import Store

_campaigns: Dict[str, spec.Campaign] = {}


def episode_task(file: str, text: str, digest: str, number: int):
    """What a worker runs: one episode of the campaign of this text (read once per worker)."""
    if digest not in _campaigns:
        _campaigns[digest] = spec.load(file, text)
    return episode.run(_campaigns[digest], number)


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


def _client(workers: Optional[int], scheduler: Optional[str]):
    from distributed import Client, LocalCluster

    logging.getLogger("distributed").setLevel(logging.ERROR)
    if scheduler:
        try:
            return Client(scheduler, timeout=20), None
        except (OSError, TimeoutError, ValueError) as e:
            raise spec.InputError(f"--scheduler {scheduler}: no Dask scheduler answers there ({e})") from None
    cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1, processes=True,
                           dashboard_address=None, silence_logs=logging.ERROR)
    return Client(cluster), cluster


def run(file: str, output: str, *, workers: Optional[int] = None, scheduler: Optional[str] = None,
        progress: Optional[bool] = None, out: TextIO = sys.stdout) -> Dict[str, float]:
    """Runs (or resumes) the campaign of file into the database output. Returns what it did."""
    campaign = spec.load(file)
    if workers is not None and not 1 <= workers <= 1024:
        raise spec.InputError(f"--workers: expected a whole number in [1, 1024], got {workers}")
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
    if todo:
        client, cluster = _client(workers, scheduler)
        cluster_seconds = time.monotonic() - started
        try:
            window = campaign.batch * 2 + len(client.scheduler_info()["workers"])
            submit = lambda e: client.submit(episode_task, campaign.file, campaign.text, campaign.digest, e,
                                             key=f"irk-episode-{campaign.digest[:12]}-{e}", pure=False)
            pending = iter(todo)
            queue = as_completed([submit(e) for _, e in zip(range(window), pending)])
            batch = []
            for future in queue:
                batch.extend(future.result())
                future.release()
                nxt = next(pending, None)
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
    out.write(f"campaign {campaign.name}: {ran} episodes run ({len(done)} were in the database), "
              f"{campaign.total} in all, {seconds:.1f} s ({cluster_seconds:.1f} s of them starting the cluster), "
              f"{ran / running if running > 0 else 0:.2f} episodes/s -> {store.path}\n")
    return {"episodes": campaign.total, "ran": ran, "rows_written": written, "seconds": seconds,
            "cluster_seconds": cluster_seconds}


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
