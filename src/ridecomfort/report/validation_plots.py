"""Figures for model validation: measured and model transmissibilities overlaid.

Laid out as the BEV seed shows its rig correlation (bev_choppiness_seat_thesis.txt,
Figures 4.5-4.6 and 4.12-4.15): one row per path, a primary ride panel (0-3 Hz) and a
secondary ride panel (3-25 Hz), magnitude in dB over linear frequency. The measured curve
carries its 95 % interval from the coherence (Bendat & Piersol eqs. 9.90-9.91).
matplotlib is imported only when a figure is drawn.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from ridecomfort.report.plots import _pyplot

__all__ = ["transmissibility_overlay"]


def transmissibility_overlay(
    comparisons: Sequence,
    path: str | Path,
    bands: Mapping[str, tuple[float, float]] | None = None,
    title: str | None = None,
    confidence: float = 0.95,
) -> Path:
    """Write measured vs model transmissibility panels per path and band.

    Parameters
    ----------
    comparisons
        One item per path: a :class:`~ridecomfort.validate.FRFComparison`, or a sequence
        of them on the same measured path (e.g. the model before and after a fit).
    path
        Output file (.png, .svg, .pdf).
    bands
        ``{name: (f_low, f_high)}`` [Hz], one column each; default primary 0-3 Hz and
        secondary 3-25 Hz.
    title
        Figure title.
    confidence
        Level of the shaded interval of the measured magnitude.
    """
    from ridecomfort.validate.correlation import BANDS

    chosen = dict(BANDS if bands is None else bands)
    rows = [list(item) if isinstance(item, list | tuple) else [item] for item in comparisons]
    plt = _pyplot()
    figure, axes = plt.subplots(
        len(rows),
        len(chosen),
        figsize=(5.0 * len(chosen), 2.8 * len(rows) + 0.6),
        constrained_layout=True,
        squeeze=False,
    )
    for r, row in enumerate(rows):
        measured = row[0].measured
        f = measured.f
        low, high = measured.magnitude_interval(confidence)
        with np.errstate(divide="ignore"):
            low_db, high_db = 20 * np.log10(np.maximum(low, 1e-300)), 20 * np.log10(high)
        for c, (name, (f_low, f_high)) in enumerate(chosen.items()):
            ax = axes[r, c]
            mask = (f >= f_low) & (f <= f_high)
            ax.fill_between(
                f[mask],
                low_db[mask],
                high_db[mask],
                color="tab:orange",
                alpha=0.25,
                linewidth=0,
                label=f"test {confidence:.0%} interval",
            )
            ax.plot(f[mask], measured.magnitude_db[mask], color="tab:orange", label="test")
            for k, comparison in enumerate(row):
                with np.errstate(divide="ignore"):
                    model_db = 20 * np.log10(np.abs(comparison.model[mask]))
                ax.plot(
                    f[mask],
                    model_db,
                    color=f"C{0 if k == 0 else k + 1}",
                    linestyle="-" if k == len(row) - 1 else "--",
                    label=comparison.label,
                )
            ax.set_xlim(max(f_low, f[mask][0] if mask.any() else f_low), f_high)
            ax.grid(True, alpha=0.3)
            ax.set_title(f"{measured.output} / {measured.input}: {name} ride", fontsize="small")
            if c == 0:
                ax.set_ylabel("magnitude [dB]")
            if r == len(rows) - 1:
                ax.set_xlabel("frequency [Hz]")
            if r == 0 and c == 0:
                ax.legend(fontsize="x-small")
    if title:
        figure.suptitle(title)
    path = Path(path)
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return path
