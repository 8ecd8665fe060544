"""Small model documents written as Python dicts, shared by the tests."""

from __future__ import annotations


def sdof_document(mass=100.0, stiffness=4.0e4, damping=400.0) -> dict:
    """A mass on a spring-damper to a road input (the base-excited SDOF)."""
    return {
        "name": "sdof",
        "bodies": {"mass": {"mass": mass, "dofs": ["z"], "position": [0.0, 0.0, 0.5]}},
        "inputs": {"road": {"position": [0.0, 0.0, 0.0]}},
        "elements": {
            "support": {
                "kind": "spring_damper",
                "a": {"body": "mass"},
                "b": {"input": "road"},
                "direction": "z",
                "k": stiffness,
                "c": damping,
            }
        },
        "positions": {"seat": {"kind": "seat_surface", "point": {"body": "mass"}}},
    }
