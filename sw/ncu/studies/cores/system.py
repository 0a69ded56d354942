"""The NCU system top (hdl/ncu_top.v) with its default parameters, the configuration the
per-epoch budget (ncu.studies.budget) runs at its post-route Fmax. Timing only: `ncu area`
synthesises the cores one by one."""

from ncu.studies.area import AreaConfig

#: configurations `ncu timing` places and routes besides every module's AREA
TIMING_CONFIGS = [AreaConfig("ncu_top defaults", "ncu_top", {}, note="the system")]

#: `ncu timing`: the system has no single cycle figure (the budget has them per epoch)
TIMING = {"title": "NCU system (ncu_top, default parameters)", "cycles": None}
