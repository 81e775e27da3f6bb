"""The `cosim` command line: run, nets, config (and the commands other modules add).

Bad input is one line on stderr and exit code 2, never a traceback; Ctrl-C is exit 130.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

EXIT_BAD_INPUT = 2
EXIT_INTERRUPTED = 130


def _user_errors() -> tuple[type[BaseException], ...]:
    """Exceptions that mean 'the input is wrong' (each carries a one-line message)."""
    from cosim.configio import ConfigError
    from cosim.routes import RouteError
    from cosim.traffic import TrafficError

    errors: list[type[BaseException]] = [ConfigError, RouteError, TrafficError, FileNotFoundError]
    return tuple(errors)


def cmd_run(args: argparse.Namespace) -> int:
    from cosim.config import load_run_config
    from cosim.experiment import run

    cfg = load_run_config(args.config, args.set or [])
    out = Path(args.out) if args.out else Path("runs") / Path(args.config).stem
    metrics = run(cfg, out)
    col, dmg = metrics["collisions"], metrics["damage"]
    print(
        f"{out}: {metrics['status']} · {metrics['laps']:.2f} laps in {metrics['sim_time_s']:.0f} s "
        f"· mean {metrics['mean_speed_kmh']:.1f} km/h · contacts {col['total']} "
        f"(host {col['host']}) · damage host {dmg['host']:g} agents {dmg['agents']:g} "
        f"· {metrics['steps_per_s']:.0f} steps/s"
    )
    if metrics["status"] != "ok":
        print(f"error: {metrics.get('error')}", file=sys.stderr)
        return 1
    return 0


def cmd_nets_build(args: argparse.Namespace) -> int:
    from cosim import tracks
    from cosim.trackplot import plot_tracks

    paths = tracks.build_all(args.specs, args.out)
    for p in paths:
        print(p)
    if not args.no_figure:
        print(plot_tracks(Path(args.out) / "tracks.png"))
    return 0


def cmd_config_show(args: argparse.Namespace) -> int:
    import yaml

    from cosim.config import load_run_config, to_dict

    cfg = load_run_config(args.config, args.set or [])
    print(yaml.safe_dump(to_dict(cfg), sort_keys=False), end="")
    return 0


def cmd_config_reference(args: argparse.Namespace) -> int:
    from cosim.config import reference

    text = reference()
    if args.out:
        Path(args.out).write_text(text)
    else:
        print(text, end="")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="cosim", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("run", help="run one experiment file")
    p.add_argument("config", help="experiment YAML")
    p.add_argument("--set", action="append", metavar="KEY.PATH=VALUE", help="override a key")
    p.add_argument("--out", help="output folder (default runs/<config name>)")
    p.set_defaults(func=cmd_run)

    nets = sub.add_parser("nets", help="track networks").add_subparsers(dest="what", required=True)
    p = nets.add_parser("build", help="build sumo_nets/*.net.xml from the track specs")
    p.add_argument("--specs", default="sumo_nets/specs")
    p.add_argument("--out", default="sumo_nets")
    p.add_argument("--no-figure", action="store_true", help="skip sumo_nets/tracks.png")
    p.set_defaults(func=cmd_nets_build)

    conf = sub.add_parser("config", help="configuration").add_subparsers(dest="what", required=True)
    p = conf.add_parser("show", help="print the resolved configuration of an experiment")
    p.add_argument("config")
    p.add_argument("--set", action="append", metavar="KEY.PATH=VALUE")
    p.set_defaults(func=cmd_config_show)
    p = conf.add_parser("reference", help="print (or write) the reference of every key")
    p.add_argument("--out")
    p.set_defaults(func=cmd_config_reference)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except _user_errors() as error:
        print(f"error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT


if __name__ == "__main__":
    sys.exit(main())


__all__ = ["main", "json"]
