"""One module per `flexgait` verb: add_arguments(parser) and main(args)."""
