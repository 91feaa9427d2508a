"""``workbench cache info|prune``: show or trim the stage caches (``workbench.storage.caches``).

JSON keys: those of ``caches.cache_info()`` (info) and ``caches.prune_caches()`` (prune).
"""

from __future__ import annotations

import argparse
import json
import os
import sys

from workbench.commands.options import add_cache_folder_argument, add_json_argument
from workbench.storage.caches import DEFAULT_GRACE_MINUTES, cache_info, prune_caches


def _human(n: int) -> str:
    for unit in ("B", "kB", "MB", "GB", "TB"):
        if n < 1000 or unit == "TB":
            return f"{n:.0f} {unit}" if unit == "B" else f"{n:.1f} {unit}"
        n /= 1000.0
    return f"{n} B"


def _age(days: float | None) -> str:
    if days is None:
        return "-"
    if days < 1 / 24:
        return f"{days * 1440:.0f} min"
    if days < 2:
        return f"{days * 24:.1f} h"
    return f"{days:.1f} d"


def cmd_cache(args: argparse.Namespace) -> int:
    if args.cache is not None:
        os.environ["WORKBENCH_CACHE"] = str(args.cache)
    if args.action == "info":
        info = cache_info()
        if args.json:
            print(json.dumps(info))
            return 0
        print(f"{'cache':16s} {'entries':>7s} {'size':>9s} {'newest':>8s} {'oldest':>8s}  folder")
        for f in info["folders"]:
            tmp = f"  ({f['temporaries']} temporary files)" if f["temporaries"] else ""
            print(
                f"{f['name']:16s} {f['entries']:7d} {_human(f['size_bytes']):>9s}"
                f" {_age(f['newest_days']):>8s} {_age(f['oldest_days']):>8s}  {f['path']}"
                f"{'' if f['exists'] else ' (none)'}{tmp}"
            )
        print(f"{'total':16s} {info['entries']:7d} {_human(info['size_bytes']):>9s}")
        return 0
    out = prune_caches(
        older_than_days=args.older_than,
        max_size_gb=args.max_size,
        dry_run=args.dry_run,
        grace_minutes=args.grace_minutes,
    )
    if args.json:
        print(json.dumps(out))
        return 1 if out["failed"] else 0
    verb = "would remove" if out["dry_run"] else "removed"
    for e in out["removed"]:
        print(f"{verb} {e['folder']}/{e['key']} ({_human(e['size_bytes'])}, {_age(e['age_days'])})")
    for e in out["kept_recent"] + out["kept_in_use"]:
        print(f"kept {e['folder']}/{e['key']}: written within the last {args.grace_minutes:g} min")
    for e in out["failed"]:
        print(f"could not remove {e['folder']}/{e['key']}: {e['error']}", file=sys.stderr)
    print(
        f"{verb} {len(out['removed'])} entries, {_human(out['freed_bytes'])};"
        f" caches {_human(out['size_before_bytes'])} -> {_human(out['size_after_bytes'])}"
    )
    return 1 if out["failed"] else 0


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "cache",
        help="show or trim the stage caches (mesh, reduction, study dynamics/post)",
        description="info: entries, size and age of every cache folder. prune: remove entries unused"
        " for DAYS and/or the least recently used until the caches hold at most GB; entries written"
        " in the last --grace-minutes are always kept; nothing outside the cache folders is touched.",
    )
    p.add_argument("action", choices=("info", "prune"))
    add_cache_folder_argument(
        p, "--cache", "cache base folder", "$WORKBENCH_CACHE; without it the stages' defaults"
    )
    p.add_argument(
        "--older-than", type=float, metavar="DAYS", help="prune: entries unused for DAYS days"
    )
    p.add_argument(
        "--max-size",
        type=float,
        metavar="GB",
        help="prune: least recently used first until the caches hold at most GB gigabytes",
    )
    p.add_argument(
        "--grace-minutes",
        type=float,
        default=DEFAULT_GRACE_MINUTES,
        metavar="MIN",
        help=f"prune: never remove an entry written in the last MIN minutes (default {DEFAULT_GRACE_MINUTES:g})",
    )
    p.add_argument("--dry-run", action="store_true", help="prune: list, remove nothing")
    add_json_argument(p)
    p.set_defaults(func=cmd_cache)
