"""GNSS/INS navigation (docs/design.md §5): the `Navigator` (ncu.nav.navigator), its
measurement models (ncu.nav.models), the integrity gate (ncu.nav.gate), the RTS
smoother (ncu.nav.smoother), and errors, summaries and the evaluation protocol
(ncu.nav.evaluate)."""

from ncu.nav.config import CHANNELS, THESIS_LEVELS, Denoise, NavConfig
from ncu.nav.evaluate import (
    SOLUTION_COLUMNS,
    EvalPlan,
    evaluate,
    format_eval,
    format_summary,
    horizontal_errors,
    monte_carlo,
    nees,
    outage_errors,
    precision_difference,
    reference_track,
    summarize,
    write_solution,
    write_tracks,
)
from ncu.nav.gate import IntegrityGate
from ncu.nav.navigator import (
    Navigator,
    check_outages,
    denoise_imu,
    in_windows,
    initial_alignment,
    outage_series,
    outage_windows,
    run,
    static_flags,
    thin_mask,
)
from ncu.nav.result import NavResult, Smoothed

__all__ = [
    "CHANNELS",
    "SOLUTION_COLUMNS",
    "THESIS_LEVELS",
    "Denoise",
    "EvalPlan",
    "IntegrityGate",
    "NavConfig",
    "NavResult",
    "Navigator",
    "Smoothed",
    "check_outages",
    "denoise_imu",
    "evaluate",
    "format_eval",
    "format_summary",
    "horizontal_errors",
    "in_windows",
    "initial_alignment",
    "monte_carlo",
    "nees",
    "outage_errors",
    "outage_series",
    "outage_windows",
    "precision_difference",
    "reference_track",
    "run",
    "static_flags",
    "summarize",
    "thin_mask",
    "write_solution",
    "write_tracks",
]
