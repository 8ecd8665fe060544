"""``ridecomfort modes MODEL``: natural frequencies, damping ratios and mode shapes."""

from __future__ import annotations

from ridecomfort.cli._common import add_json_argument, add_model_argument, add_set_argument, load
from ridecomfort.cli._output import print_json, print_table


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "modes", help="natural frequencies, damping ratios, mode shapes and energy shares"
    )
    add_model_argument(parser)
    add_set_argument(parser)
    parser.add_argument(
        "--static",
        action="store_true",
        help="also print the static deflection and preload of every element under gravity",
    )
    add_json_argument(parser)
    parser.set_defaults(run=run)


def run(args) -> int:
    from ridecomfort.solve import modal_analysis, static_equilibrium

    model = load(args)
    system = model.assemble()
    modes = modal_analysis(system)
    static = static_equilibrium(system) if args.static else None
    if args.json:
        result = {
            "model": model.name,
            "stability": modes.stability,
            "poles": [{"real": p.real, "imag": p.imag} for p in modes.poles],
            "modes": [
                row
                | {"shape": dict(zip(modes.dofs, modes.shapes[:, row["mode"] - 1], strict=True))}
                for row in modes.table()
            ],
        }
        if static:
            result["static"] = static.outputs
        print_json(result)
        return 0
    print(f"{model.name}: {system.n_dofs} DOFs; {modes.stability}")
    rows = []
    for row in modes.table():
        shares = sorted(row["energy_shares"].items(), key=lambda item: -item[1])
        energy = ", ".join(f"{dof} {100 * share:.0f}%" for dof, share in shares if share >= 0.05)
        rows.append(
            [
                row["mode"],
                "rigid" if row["rigid_body"] else f"{row['frequency_hz']:.4g}",
                f"{row['damped_frequency_hz']:.4g}",
                f"{row['damping_ratio']:.3f}",
                energy,
            ]
        )
    print_table(["mode", "f_n [Hz]", "f_d [Hz]", "zeta", "kinetic energy"], rows)
    if static:
        print("\nstatic equilibrium under gravity")
        element_rows = [
            [
                name.rsplit(".", 1)[0],
                1000 * value,
                static.outputs[name[: -len("deflection")] + "force"],
            ]
            for name, value in static.outputs.items()
            if name.endswith(".deflection")
        ]
        print_table(["element", "deflection [mm]", "force [N]"], element_rows)
    return 0
