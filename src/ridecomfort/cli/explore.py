"""``ridecomfort explore MODEL [--params a,b,c] [--port N]``: a local web app that re-rates the
ride as parameter sliders move (Dash, on 127.0.0.1)."""

from __future__ import annotations

from ridecomfort.cli._common import add_model_argument, add_set_argument, load


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "explore",
        help="local web app: parameter sliders, live transmissibility, PSD and ISO 2631-1 "
        "ratings (needs ridecomfort[explore])",
    )
    add_model_argument(parser)
    parser.add_argument(
        "--params",
        metavar="A,B,C",
        help="parameters to put on sliders, each optionally with bounds: "
        "'seat_suspension.k=15N/mm:45N/mm,seat_suspension.c' (default bounds: baseline "
        "+/-50 %%; default parameters: the seat's and a suspension's k and c)",
    )
    parser.add_argument("--road", default="C", metavar="CLASS", help="initial ISO 8608 class")
    parser.add_argument("--speed", default="60km/h", metavar="V", help="initial speed")
    parser.add_argument("--port", type=int, default=8050, help="port on 127.0.0.1 (default 8050)")
    parser.add_argument(
        "--save-dir",
        default=".",
        metavar="DIR",
        help="folder where 'save design' writes model files (default: current folder)",
    )
    add_set_argument(parser)
    parser.set_defaults(run=run)


def run(args) -> int:
    from ridecomfort.explore.app import serve
    from ridecomfort.explore.engine import Explorer, parse_params
    from ridecomfort.units import to_si

    model = load(args)
    space = parse_params(model, args.params)
    explorer = Explorer(model, space)
    speed = to_si(
        args.speed if any(c.isalpha() for c in args.speed) else float(args.speed),
        "speed",
        field="--speed",
    )
    serve(
        explorer,
        port=args.port,
        road=args.road.strip().upper(),
        speed_kmh=speed * 3.6,
        save_dir=args.save_dir,
    )
    return 0
