"""``adaptfuzz app``: serve the local web app for an experiment (docs/app.md)."""

from __future__ import annotations

from ..errors import ConfigError

__all__ = ["add_parser", "cmd_app"]


def cmd_app(args) -> int:
    from ..config import Experiment

    if not 1 <= args.port <= 65535:
        raise ConfigError("--port", f"must lie in 1 .. 65535, got {args.port}")
    exp = Experiment.load(args.experiment)  # a bad experiment fails here, with the CLI's message
    try:
        from ..app import serve
    except ImportError as exc:
        raise ConfigError("app", str(exc)) from None
    return serve(exp, port=args.port, open_browser=not args.no_browser)


def add_parser(subparsers) -> None:
    """Add ``app`` to the CLI's subparsers."""
    a = subparsers.add_parser("app", help="tune an experiment live in the browser (local web app)",
                              description="Serve a local web app on http://127.0.0.1:PORT/: controls for the experiment's "
                                          "keys, linked plots, metrics, Theta-hat and the fuzzy sets, overlays of the "
                                          "previous run and of baselines, downloads of the settings (TOML) and the "
                                          "trajectory (CSV). Ctrl-C stops it. Needs the 'app' extra.")
    a.add_argument("experiment", nargs="?", default="paper", help="packaged name or TOML path (default: paper)")
    a.add_argument("--port", type=int, default=5006, help="port on 127.0.0.1 (default: 5006)")
    a.add_argument("--no-browser", action="store_true", help="do not open a browser tab")
    a.set_defaults(func=cmd_app)
