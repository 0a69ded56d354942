"""Scale-factor states (the 21-state filter, as KF-GINS): on a simulated drive whose
IMU has 0.5 % gyro z and 1 % accelerometer scale-factor errors they are estimated from
the turns and accelerations of the aided part, the following outage is better than
with the 15-state filter, and the RTS smoother runs over the larger state."""

import numpy as np
import pytest
from nav_fixtures import drive_dir  # noqa: F401  (pytest fixture)

from ncu import nav
from ncu.nav import simcheck


def test_scale_factors_estimated_and_beat_the_15_state_filter():
    off = simcheck.scale_factor_check(1, False)
    on = simcheck.scale_factor_check(1, True)
    assert off.states == 15 and on.states == 21
    assert off.gyro_scale_est == (0.0, 0.0, 0.0)
    # gyro z from the turns; accelerometer x (the vehicle's right: the turns'
    # centripetal force) from the aided 120 s
    assert abs(on.gyro_scale_est[2] - on.gyro_scale_true[2]) < 0.001, on
    assert abs(on.accel_scale_est[0] - on.accel_scale_true[0]) < 0.0025, on
    assert on.outage_max_error_m < 0.8 * off.outage_max_error_m, (on, off)


def test_scale_factor_states_with_mounting_states_and_the_smoother():
    """23 states with the mounting pitch and azimuth; the smoother bridges the outage
    better than the causal filter and its sds stay below the filter's."""
    ds = simcheck.simulated(2)
    outs = [(120.0, 20.0)]
    res = nav.run(ds, nav.NavConfig(scale_factors=True, smooth=True), outs, gnss_rate=1.0)
    assert res.stats["states"] == 23 and res.scale_factors.shape == (len(res.bias_t), 6)
    assert res.state_sd.shape[1] == 23
    s = nav.summarize(res, ds, outs)
    assert s["smoothed"]["mean_max_horizontal_error_m"] < 0.5 * s["mean_max_horizontal_error_m"]
    assert res.smoothed is not None
    k = np.searchsorted(res.t, ds.gnss.t[0] + 135.0)
    j = np.searchsorted(res.bias_t, res.t[k]) - 1
    assert res.smoothed.sd_pos[k, 0] < res.state_sd[j, 0]


def test_filter_table_in_nav_toml():
    """nav.toml's [filter] keys are checked like every other table."""
    from ncu import data

    data.check_settings(data.parse_override("filter.scale_factors=true"), "--set")
    with pytest.raises(data.DataError, match="scale_factor"):
        data.check_settings({"filter": {"scale_factor": True}}, "--set")


def test_tune_noise_scale_rule():
    """ncu tune's process noise scale: the candidate whose outage NEES is closest to 3
    as a ratio (1.5 is as far from 3 as 6), ties to the larger scale."""
    from ncu.nav.tune import choose_noise_scale

    def rows(pairs):
        return [{"process_noise_scale": k, "nees_position": x} for k, x in pairs]

    assert choose_noise_scale(rows([(0.35, 3.35), (0.5, 2.16), (1.0, 1.16)])) == 0.35
    assert choose_noise_scale(rows([(0.5, 6.0), (1.0, 1.5)])) == 1.0
    assert choose_noise_scale(rows([(0.5, 7.0), (1.0, 1.6)])) == 1.0
    assert choose_noise_scale(rows([(0.5, 4.0), (1.0, 2.0)])) == 0.5


def test_tune_noise_scale_walk():
    """ncu tune scores the process noise scales from 1 towards NEES 3 and stops once
    the NEES crosses 3 (it falls as the scale grows): the candidate closest to 3 is
    among those scored, and no more are run than needed."""
    from ncu.nav.tune import NOISE_SCALES, choose_noise_scale, walk_noise_scales

    for nees_at_1, power in ((1.6, 1.2), (4.0, 1.0), (1.16, 1.5), (0.2, 1.0), (50.0, 1.0)):

        def score(k, a=nees_at_1, p=power):
            return {"nees_position": a / k**p}

        rows = walk_noise_scales(score)
        every = [{"process_noise_scale": k, **score(k)} for k in NOISE_SCALES]
        assert choose_noise_scale(rows) == choose_noise_scale(every), (nees_at_1, power)
        ks = [r["process_noise_scale"] for r in rows]
        assert ks == sorted(ks) and 1.0 in ks and len(set(ks)) == len(ks)
        # stops at the first crossing: at most one candidate beyond it
        above = [r["nees_position"] > 3.0 for r in rows]
        assert sum(a != b for a, b in zip(above[:-1], above[1:], strict=True)) <= 1
    # score(1) given: not recomputed
    calls = []
    walk_noise_scales(lambda k: calls.append(k) or {"nees_position": 3.5}, {"nees_position": 2.9})
    assert 1.0 not in calls and calls == [0.7]


@pytest.mark.slow
def test_drive_nav_toml_holds_what_ncu_tune_chooses(drive_dir):  # noqa: F811
    """`ncu tune` on the drive's first half (minutes: -m slow) chooses the values its
    nav.toml holds."""
    from ncu import data
    from ncu.nav import tune

    ds = data.load(drive_dir)
    rep = tune.tune(ds)
    assert rep["split_s"] == pytest.approx(274.5, abs=0.01)
    prof = ds.profile
    assert rep["settings"]["profile"] == {
        "gyro_vibration": prof.gyro_vibration,
        "accel_vibration": prof.accel_vibration,
    }
    assert rep["settings"]["filter"] == {
        "process_noise_scale": ds.process_noise_scale,
        "scale_factors": ds.scale_factors,
    }
