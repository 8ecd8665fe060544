"""Explorer update latency: a slider move on the 24-DOF truck, three ways.

1. compute: :meth:`Explorer.evaluate` (superposed matrices, ISO 2631-1 rating of every
   position, FRF and PSD of one channel on the fixed 800-point grid), in process;
2. server: the same move as an HTTP request to the running Dash app (callback, figure
   dictionaries, JSON), measured from a client on 127.0.0.1;
3. browser (with ``--browser``, needs Debian's chromium and playwright): key press on a
   slider thumb in headless Chromium until the page shows the new comfort number.

Issue 9 sets the budget: under 200 ms per slider move.

    python benchmarks/bench_explore.py [--model truck_3axle_24dof] [--moves 20] [--browser]
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import threading
import time
import urllib.request
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import ridecomfort as rc  # noqa: E402
from ridecomfort.explore.app import build_app  # noqa: E402
from ridecomfort.explore.engine import Explorer, parse_params  # noqa: E402

BUDGET_MS = 200.0


def summary(label: str, times: list[float]) -> str:
    ordered = sorted(times)
    p90 = ordered[min(len(ordered) - 1, int(0.9 * len(ordered)))]
    verdict = "within" if statistics.median(times) < BUDGET_MS else "OVER"
    return (
        f"{label:<34} median {statistics.median(times):6.1f} ms   p90 {p90:6.1f} ms   "
        f"max {max(times):6.1f} ms   ({verdict} the {BUDGET_MS:.0f} ms budget)"
    )


def bench_compute(explorer: Explorer, moves: int) -> list[float]:
    slider, channel = explorer.sliders[0], explorer.default_channel
    explorer.evaluate({}, "C", 60.0, channel, explorer.inputs[0])  # warm-up
    times = []
    for i in range(moves):
        value = slider.lower + (i + 1) / (moves + 1) * (slider.upper - slider.lower)
        start = time.perf_counter()
        explorer.evaluate({slider.name: value}, "C", 60.0, channel, explorer.inputs[0])
        times.append(1e3 * (time.perf_counter() - start))
    return times


def bench_server(explorer: Explorer, moves: int, port: int) -> list[float]:
    import logging

    from werkzeug.serving import make_server

    logging.getLogger("werkzeug").setLevel(logging.WARNING)  # no line per request

    app = build_app(explorer)
    server = make_server("127.0.0.1", port, app.server, threaded=True)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        url = f"http://127.0.0.1:{port}/_dash-update-component"
        outputs = (
            "..transmissibility.figure...psd.figure...comfort-table.children..."
            'status.children...{"index":["ALL"],"type":"param-value"}.children..'
        )
        slider = explorer.sliders[0]
        times = []
        for i in range(moves + 1):
            values = [s.baseline for s in explorer.sliders]
            values[0] = slider.lower + (i + 1) / (moves + 2) * (slider.upper - slider.lower)
            body = {
                "output": outputs,
                "outputs": [
                    {"id": "transmissibility", "property": "figure"},
                    {"id": "psd", "property": "figure"},
                    {"id": "comfort-table", "property": "children"},
                    {"id": "status", "property": "children"},
                    [
                        {"id": {"index": k, "type": "param-value"}, "property": "children"}
                        for k in range(len(values))
                    ],
                ],
                "inputs": [
                    [
                        {"id": {"index": k, "type": "param"}, "property": "value", "value": v}
                        for k, v in enumerate(values)
                    ],
                    {"id": "road", "property": "value", "value": "C"},
                    {"id": "speed", "property": "value", "value": 60},
                    {"id": "channel", "property": "value", "value": explorer.default_channel},
                    {"id": "input", "property": "value", "value": explorer.inputs[0]},
                ],
                "changedPropIds": [
                    json.dumps({"index": 0, "type": "param"}, separators=(",", ":")) + ".value"
                ],
                "state": [],
            }
            request = urllib.request.Request(
                url, data=json.dumps(body).encode(), headers={"Content-Type": "application/json"}
            )
            start = time.perf_counter()
            with urllib.request.urlopen(request, timeout=30) as response:
                payload = response.read()
                assert response.status == 200, response.status
            if i:  # the first request warms the baseline cache
                times.append(1e3 * (time.perf_counter() - start))
        print(f"  response size {len(payload) / 1024:.0f} KiB")
        return times
    finally:
        server.shutdown()


def bench_browser(model: str, moves: int) -> list[float]:
    from tests.explore.browser import browser, explorer_server

    times = []
    with explorer_server(model, save_dir=Path("/tmp")) as url, browser() as instance:
        page = instance.new_page(viewport={"width": 1400, "height": 1000})
        page.goto(url, timeout=20_000)
        page.wait_for_selector("#av-current-driver_seat", timeout=20_000)
        page.locator("#control-0 [role=slider]").focus()
        shown = page.inner_text("#av-current-driver_seat")
        for i in range(moves):
            start = time.perf_counter()
            page.keyboard.press("PageUp" if (i // 5) % 2 == 0 else "PageDown")
            page.wait_for_function(
                "([s, old]) => document.querySelector(s).textContent !== old",
                arg=["#av-current-driver_seat", shown],
                timeout=15_000,
            )
            times.append(1e3 * (time.perf_counter() - start))
            shown = page.inner_text("#av-current-driver_seat")
    return times


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--model", default="truck_3axle_24dof")
    parser.add_argument("--moves", type=int, default=20)
    parser.add_argument("--port", type=int, default=8765)
    parser.add_argument("--browser", action="store_true", help="also time it in Chromium")
    args = parser.parse_args()
    model = rc.load_model(args.model)
    start = time.perf_counter()
    explorer = Explorer(model, parse_params(model, None))
    print(
        f"{args.model}: {len(explorer.system.dofs)} DOFs, sliders "
        f"{', '.join(s.name for s in explorer.sliders)}; explorer ready in "
        f"{time.perf_counter() - start:.1f} s; {explorer.f.size}-point grid"
    )
    print(summary("compute (Explorer.evaluate)", bench_compute(explorer, args.moves)))
    print(
        summary("server (HTTP callback round trip)", bench_server(explorer, args.moves, args.port))
    )
    if args.browser:
        print(summary("browser (key press -> new number)", bench_browser(args.model, args.moves)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
