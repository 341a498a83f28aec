"""python -m lampyr sweep STUDY.toml --out DIR [--scheduler tcp://HOST:8786] and
python -m lampyr batch SCENE.toml ... --out DIR [--scheduler ...]: design studies on this machine
or on a Dask cluster, as lampyr.sweep and lampyr.batch run them."""

from __future__ import annotations

import argparse
import sys

from . import LampyrError
from ._sweep import batch, client_for, sweep


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m lampyr", description=__doc__.split("\n\n")[0])
    commands = parser.add_subparsers(dest="command", required=True)
    s = commands.add_parser("sweep", help="the variants of a study file")
    s.add_argument("study", help="the study file (TOML, docs/design-study.md)")
    b = commands.add_parser("batch", help="many scene files, each as `lampyr run` runs it")
    b.add_argument("scenes", nargs="+", help="scene files (TOML)")
    for p, default in ((s, "lampyr-sweep"), (b, "lampyr-batch")):
        p.add_argument("--out", "-o", default=default, help="output folder (default %(default)s)")
        p.add_argument("--scheduler", help="a Dask scheduler, tcp://HOST:8786 (needs lampyr[dask])")
    args = parser.parse_args(argv)
    try:
        client = client_for(args.scheduler) if args.scheduler else None
    except ImportError as e:
        print(f"lampyr: {e}", file=sys.stderr)
        return 2
    except (OSError, TimeoutError) as e:
        print(f"lampyr: cannot reach the Dask scheduler at {args.scheduler}: {e}", file=sys.stderr)
        return 2
    try:
        if args.command == "sweep":
            result = sweep(args.study, out=args.out, client=client)
            what = args.study
        else:
            result = batch(args.scenes, out=args.out, client=client)
            what = f"{len(args.scenes)} scenes"
    except LampyrError as e:
        print(f"lampyr: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"\nlampyr: interrupted: the variants finished so far are in {args.out}; the same command again runs only the others", file=sys.stderr)
        return 130
    finally:
        if client is not None:
            client.close()
    total = result.ran + result.reused
    print(f"lampyr {args.command}: {what}: {total} variants, {result.ran} run now, {result.reused} done before, {result.failed} failed")
    for row in result.rows:
        if row.get("error"):
            values = ", ".join(f"{k} = {v}" for k, v in row["values"].items())
            print(f"lampyr: variant {row['id']} ({values}) failed: {row['error']}", file=sys.stderr)
    print(f"{result.csv}: {', '.join(result.files)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
