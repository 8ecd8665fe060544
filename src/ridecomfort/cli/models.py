"""``ridecomfort models``: list the bundled models."""

from __future__ import annotations

from ridecomfort.cli._common import add_json_argument
from ridecomfort.cli._output import print_json, print_table


def register(subparsers) -> None:
    parser = subparsers.add_parser("models", help="list the bundled models")
    add_json_argument(parser)
    parser.set_defaults(run=run)


def run(args) -> int:
    from ridecomfort.library import bundled_models
    from ridecomfort.model import load_model

    rows = []
    for name in bundled_models():
        model = load_model(name)
        spec = model.spec
        rows.append(
            {
                "name": name,
                # assembled: flexible-body modes and occupants' DOFs count too
                "dofs": model.assemble().n_dofs,
                "inputs": len(spec.inputs),
                "description": spec.description,
            }
        )
    if args.json:
        print_json(rows)
    else:
        print_table(
            ["name", "dofs", "inputs", "description"],
            [[row["name"], row["dofs"], row["inputs"], row["description"]] for row in rows],
        )
    return 0
