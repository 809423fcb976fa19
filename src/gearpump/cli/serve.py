"""``gearpump serve [PUMP.toml] [--port 8765] [--host 127.0.0.1]`` (issue 15): the design explorer,
a web page that edits a pump file and shows the analyses of the edited design."""

from __future__ import annotations

import sys

from gearpump.errors import InputError


def register(subparsers):
    p = subparsers.add_parser(
        "serve", help="the design explorer: edit a pump file in the browser and see its "
                      "geometry, modes, dynamics, LP point and loads")
    p.add_argument("file", nargs="?", default=None,
                   help="pump file of the first design (default: the shipped Table 6 example)")
    p.add_argument("--port", type=int, default=8765, help="TCP port (default 8765; 0: any free)")
    p.add_argument("--host", default="127.0.0.1",
                   help="address to bind (default 127.0.0.1, this machine only; 0.0.0.0 opens "
                        "it to the network)")
    p.set_defaults(run=run)


def run(args) -> int:
    from gearpump.cli.demo import example_path
    from gearpump.explorer import serve

    if not 0 <= args.port <= 65535:
        raise InputError("--port", args.port, "must lie in [0, 65535]")
    path = args.file or str(example_path("ch3_table6.toml"))

    def ready(url: str) -> None:
        print(f"gearpump explorer on {url}  (Ctrl-C to stop)", flush=True)

    try:
        serve(path, host=args.host, port=args.port, ready=ready)
    except OSError as exc:
        if exc.errno in (98, 48, 10048):          # address in use (Linux, macOS, Windows)
            raise InputError("--port", args.port, "is in use by another program; give "
                             "another --port (or 0 for any free one)") from None
        if isinstance(exc, __import__("socket").gaierror) or exc.errno in (99, 49, 11001):
            raise InputError("--host", args.host, "is not an address of this machine") from None
        raise
    except KeyboardInterrupt:
        print("explorer stopped", file=sys.stderr)
    return 0
