"""``flexgait delays``: the conduction-delay table of every pathway (flexgait_common/config/pathways.yaml)."""
from __future__ import annotations

import json


def add_arguments(p) -> None:
    p.add_argument("--markdown", action="store_true", help="print the table as Markdown (docs/DELAYS.md)")
    p.add_argument("--json", action="store_true", help="print one JSON object per pathway")
    p.add_argument("--file", default=None, help="pathway table to read (default: the shipped one)")


def main(args) -> int:
    from flexgait_common.delays import Pathways

    pw = Pathways.load(args.file)
    if args.json:
        for row in pw.rows():
            print(json.dumps(row))
    elif args.markdown:
        print(pw.markdown())
    else:
        for r in pw.rows():
            print(f"{r['pathway']:<22} {r['frm']:>12} -> {r['to']:<12} {r['topic']:<16} {r['delay_s'] * 1e3:6.1f} ms")
    return 0
