"""irk campaign run|show|report|tune|scaling: what the irk command line runs for `irk campaign` (and what
`python3 -m irk.campaign` runs). Errors in what the user gave: one line `irk: error: ...`, exit 2."""

from __future__ import annotations

import argparse
import sys

from .. import InputError


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # argparse's own usage errors, in irk's words
        sys.stderr.write(f"irk: error: {message} (see irk campaign --help)\n")
        sys.exit(2)


def _whole(text: str) -> int:
    try:
        return int(text, 10)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="irk campaign", description="Randomized episodes on a Dask cluster, results in SQLite")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    r = sub.add_parser("run", help="Run (or resume) a campaign file's episodes into a database")
    r.add_argument("file", help="The campaign file (YAML, docs/campaign.md)")
    r.add_argument("-o", "--output", required=True, help="The database (SQLite) it writes; the same command resumes")
    r.add_argument("--workers", type=_whole, help="Workers of the local cluster (default: the cores there are)")
    r.add_argument("--scheduler", help="The address of a running Dask scheduler, in place of a local cluster")
    r.add_argument("--no-progress", action="store_true", help="No progress line, even on a terminal")
    s = sub.add_parser("show", help="Write one episode as an ordinary scenario file (irk run replays it)")
    s.add_argument("database")
    s.add_argument("episode", type=_whole)
    s.add_argument("-o", "--output", required=True, help="The scenario file to write")
    s.add_argument("--force", action="store_true", help="Replace a file irk campaign show wrote")
    t = sub.add_parser("report", help="Failure rates, distributions, worst episodes: figures and index.html")
    t.add_argument("database")
    t.add_argument("-o", "--output", required=True, help="The report folder")
    t.add_argument("--compare", help="A second database, reported beside the first")
    t.add_argument("--force", action="store_true", help="Replace a report folder irk campaign report wrote")
    u = sub.add_parser("tune", help="irk tune on a campaign's episodes: training ones and held-out ones")
    u.add_argument("file", help="The campaign file")
    u.add_argument("-o", "--output", required=True, help="The parameter file to write (irk tune's)")
    u.add_argument("--train", type=_whole, default=8, help="Training episodes: the campaign's first ones (default 8)")
    u.add_argument("--held-out", type=_whole, default=8, help="Held-out episodes: the next ones (default 8)")
    u.add_argument("--iterations", type=_whole, default=3, help="Ceres iterations at most (default 3)")
    u.add_argument("--params", default="", help="Parameters a,b,... (default: every one that matters)")
    u.add_argument("--force", action="store_true", help="Replace a parameter file irk tune wrote")
    u.add_argument("--workers", type=_whole, help="Workers of the local cluster that runs the rates' episodes")
    u.add_argument("--scheduler", help="The address of a running Dask scheduler, in place of a local cluster")
    g = sub.add_parser("scaling", help="Episodes per second against workers and Dask's overhead: scaling.json, scaling.png")
    g.add_argument("file", help="The campaign file, run once per worker count (each into a new database, removed after)")
    g.add_argument("-o", "--output", required=True, help="The folder of scaling.json and scaling.png")
    g.add_argument("--workers", default="1,2", help="The LocalCluster's worker counts, e.g. 1,2 (default 1,2)")
    g.add_argument("--force", action="store_true", help="Replace a folder irk campaign scaling wrote")
    return p


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    from . import report, run, show

    try:
        if args.command == "run":
            run(args.file, args.output, workers=args.workers, scheduler=args.scheduler,
                progress=False if args.no_progress else None)
        elif args.command == "tune":
            from .tuning import tune

            tune(args.file, args.output, train=args.train, held_out=args.held_out, iterations=args.iterations,
                 params=args.params, force=args.force, workers=args.workers, scheduler=args.scheduler)
        elif args.command == "scaling":
            from .throughput import scaling

            scaling(args.file, args.output, workers=args.workers, force=args.force)
        elif args.command == "show":
            print(show(args.database, args.episode, args.output, force=args.force))
        else:
            print(report(args.database, args.output, compare=args.compare, force=args.force))
    except InputError as e:
        sys.stderr.write(f"irk: error: {e}\n")
        return 2
    except KeyboardInterrupt:
        sys.stderr.write("irk: interrupted: nothing written\n" if args.command in ("tune", "scaling") else
                         "irk: interrupted: the batches committed are kept; the same command resumes\n")
        return 130
    except Exception as e:  # a failure of the run, not of the input: one line, as the C++ commands say it
        sys.stderr.write(f"irk: failed: {type(e).__name__}: {e}\n")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
