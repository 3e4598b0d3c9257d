"""Campaigns: thousands of randomized episodes of irk and its baselines on a Dask cluster, their
metrics in an SQLite database, a report of the failure rates (docs/campaign.md).

    import irk.campaign
    irk.campaign.run("data/campaigns/irk7_random.yaml", "irk7.db", workers=2)
    irk.campaign.show("irk7.db", 17, "episode17.yaml")   # an ordinary scenario file: irk run replays it
    irk.campaign.report("irk7.db", "report")
    irk.campaign.scaling("data/campaigns/irk7_scaling.yaml", "scaling", workers=[1, 2])
"""

from __future__ import annotations

import os
from typing import Optional

from .. import InputError
from . import episode, spec
from .runner import run
from .store import Store

__all__ = ["run", "show", "report", "load", "tune", "scaling"]

load = spec.load
SHOW_MARK = "# Episode "


def campaign_of(store: Store) -> spec.Campaign:
    """The campaign a database recorded, read again from its text (its paths as they were)."""
    meta = store.meta()
    return spec.load(meta["file"], meta["text"])


def show(database: str, number: int, output: str, *, force: bool = False) -> str:
    """Writes episode `number` of the database's campaign as a scenario file; returns its path."""
    store = Store.reader(database)
    try:
        campaign = campaign_of(store)
    finally:
        store.close()
    if not 0 <= number < campaign.total:
        raise InputError(f"EPISODE: expected an episode in [0, {campaign.total - 1}] of campaign {campaign.name}, got {number}")
    if os.path.isdir(output):
        raise InputError(f"{output}: a folder; expected the scenario file to write")
    if os.path.exists(output):
        with open(output, "rb") as f:
            ours = f.read(len(SHOW_MARK)) == SHOW_MARK.encode()
        if not (force and ours):
            raise InputError(f"{output}: exists; " + ("--force replaces it" if ours else
                             "irk campaign show did not write it, so it is never replaced"))
    text = episode.text(campaign, number)
    try:
        with open(output, "w") as f:
            f.write(text)
    except OSError as e:
        raise InputError(f"{output}: cannot write the scenario file ({e.strerror})") from None
    return output


def tune(file: str, output: str, **options):
    """irk tune on the campaign's episodes (tuning.tune): training and held-out failure rates before and after."""
    from .tuning import tune as tune_on_episodes

    return tune_on_episodes(file, output, **options)


def scaling(file: str, folder: str, *, workers="1,2", force: bool = False) -> dict:
    """Runs the campaign on a LocalCluster of each worker count ("1,2" or [1, 2]) and writes
    folder/scaling.json and folder/scaling.png (scaling.scaling); returns what scaling.json holds."""
    from .throughput import scaling as measure

    return measure(file, folder, workers=workers, force=force)


def report(database: str, output: str, *, compare: Optional[str] = None, force: bool = False) -> str:
    """Writes the database's report (index.html and its figures) into the folder output."""
    from .reporting import write_report

    return write_report(database, output, compare=compare, force=force)
