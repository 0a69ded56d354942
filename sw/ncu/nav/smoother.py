"""Rauch-Tung-Striebel smoother for the closed-loop error-state filter (post-processing,
float64, not the embedded path).

The forward run (NavConfig.smooth) records at every covariance propagation j: its time
t_j, Phi_j, the covariance before it (the previous step's a-posteriori one, resets
included) P⁺_{j-1}, the prediction P⁻_j, and dx_j, the sum of the corrections fed back
after it. In closed loop the filtered error estimate is zero after each feedback, so the
smoothed error of the a-posteriori nominal state at t_j, δ_j, obeys

    δ⁻_j = dx_j + δ_j                     (the error of the a-priori nominal at t_j)
    C_{j-1} = P⁺_{j-1} Phi_jᵀ (P⁻_j)⁻¹
    δ_{j-1} = C_{j-1} δ⁻_j,   P^s_{j-1} = P⁺_{j-1} + C_{j-1} (P^s_j - P⁻_j) C_{j-1}ᵀ

from δ_J = 0, P^s_J = P⁻_J. The nominal solution between t_{j-1} and t_j moves from the
a-posteriori state at t_{j-1} to the a-priori one at t_j: its smoothed error is
interpolated linearly between δ_{j-1} and δ⁻_j, and the solution corrected by it
(position, velocity; the antenna by the same position correction).
"""

from __future__ import annotations

import numpy as np

from ncu import earth
from ncu.nav.result import NavResult, Smoothed


def smooth(res: NavResult) -> Smoothed:
    log = res.smooth_log
    if not log or len(log) < 2:
        raise ValueError("no smoother record: run with NavConfig(smooth=True)")
    nj = len(log)
    n = len(log[0][4])
    t = np.array([e[0] for e in log])
    post = np.zeros((nj, n))  # δ_j
    prior = np.zeros((nj, n))  # δ⁻_j
    ps = np.zeros((nj, n))  # diag P^s_j
    d = np.zeros(n)
    p_s = log[-1][3]
    post[-1], prior[-1], ps[-1] = d, log[-1][4], np.diag(p_s)
    for j in range(nj - 1, 0, -1):
        _, phi, pu_prev, pp, dx = log[j]
        dm = dx + d
        prior[j] = dm
        c = np.linalg.solve(pp, phi @ pu_prev).T
        d = c @ dm
        p_s = pu_prev + c @ (p_s - pp) @ c.T
        post[j - 1] = d
        ps[j - 1] = np.diag(p_s)
    prior[0] = post[0] + log[0][4]
    # interpolate: at a row time in (t_{j-1}, t_j] between post[j-1] and prior[j]; at
    # exactly t_j (the row after the update) post[j]
    tr = res.t
    js = np.searchsorted(t, tr, side="left")  # t[j-1] < tr <= t[j]
    at = (js < nj) & (t[np.minimum(js, nj - 1)] == tr)
    jj = np.clip(js, 1, nj - 1)
    w = np.clip((tr - t[jj - 1]) / np.maximum(t[jj] - t[jj - 1], 1e-12), 0.0, 1.0)
    e = post[jj - 1] * (1 - w)[:, None] + prior[jj] * w[:, None]
    e[at] = post[js[at]]
    e[js == 0] = post[0]
    e[js >= nj] = post[-1]
    var = ps[jj - 1] * (1 - w)[:, None] + ps[jj] * w[:, None]
    m, nn = earth.radii(res.lat)
    dlat = e[:, 0] / (m + res.h)
    dlon = e[:, 1] / ((nn + res.h) * np.cos(res.lat))
    sd = np.sqrt(np.maximum(var, 0.0))
    return Smoothed(
        lat=res.lat - dlat,
        lon=res.lon - dlon,
        h=res.h - e[:, 2],
        v=res.v - e[:, 3:6],
        ant_lat=res.ant_lat - dlat,
        ant_lon=res.ant_lon - dlon,
        ant_h=res.ant_h - e[:, 2],
        sd_pos=sd[:, 0:3],
        sd_vel=sd[:, 3:6],
    )
