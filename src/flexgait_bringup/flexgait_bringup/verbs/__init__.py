"""One module per `flexgait` verb: add_arguments(parser) and main(args)."""


def add_recorded_run(p, doc: str, out_metavar: str, out_help: str) -> None:
    """The arguments a verb on one recorded run (plot, render) starts with: the bag and --out; its
    description is the verb module's docstring ``doc`` after the title line (argparse re-wraps it)."""
    p.description = doc.split("\n\n", 1)[1]
    p.add_argument("bag", metavar="BAG", help="bag directory (or its .mcap file)")
    p.add_argument("--out", metavar=out_metavar, help=out_help)
