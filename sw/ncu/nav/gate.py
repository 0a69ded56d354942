"""GNSS integrity: the chi-square test of the innovations, per measurement block, with
de-weighting, rejection and the reset that keeps a filter from locking itself out."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.stats import chi2

from ncu import kalman
from ncu.nav.config import InverseFn, NavConfig


@dataclass(frozen=True)
class Block:
    """A group of measurement rows tested together (e.g. "pos": rows 0..2) and the
    state indices whose covariance a reset inflates."""

    name: str
    rows: np.ndarray
    states: slice


@dataclass
class Decision:
    """What the gate decided for one measurement: which rows to use, the factor on
    each row's R, and the resets to apply before the update (block, innovation)."""

    keep: np.ndarray
    r_scale: np.ndarray
    resets: list = field(default_factory=list)
    d2: float = 0.0


class IntegrityGate:
    """The normalised innovation squared d2 = yᵀ S⁻¹ y of the whole measurement
    against chi-square: d2 <= gate (quantile gate_prob): taken. Else each block alone:
    d2 <= gate: taken; gate < d2 <= reject (quantile reject_prob): de-weighted (R of the
    block scaled by d2 / gate); d2 > reject: rejected. After max_rejections rejections in
    a row the INS, not the GNSS, is taken to be wrong (e.g. after an outage longer than
    the filter's model expects) if the other block failed too during the streak (or
    there is none), or once the streak lasts max_rejection_time: the block's state
    covariance is inflated by the innovation squared and the measurement taken (a
    reset). A position jump with consistent velocity (multipath, a wrong fix) is thus
    rejected for up to max_rejection_time. The inverse of S's blocks is `inverse`."""

    def __init__(self, cfg: NavConfig, inverse: InverseFn, dtype: type) -> None:
        self.cfg, self.inverse, self.dtype = cfg, inverse, dtype
        self.chi_gate = {k: float(chi2.ppf(cfg.gate_prob, k)) for k in range(1, 7)}
        self.chi_rej = {k: float(chi2.ppf(cfg.reject_prob, k)) for k in range(1, 7)}
        self.consecutive: dict[str, int] = {}
        self.streak_start: dict[str, float] = {}
        self.streak_other_bad: dict[str, bool] = {}
        self.log: list = []  # (t, block, d2, action) when the test fired
        self.counts: dict[str, int] = {}

    def copy(self) -> IntegrityGate:
        g = IntegrityGate.__new__(IntegrityGate)
        g.__dict__.update(self.__dict__)
        g.consecutive, g.streak_start = dict(self.consecutive), dict(self.streak_start)
        g.streak_other_bad, g.counts = dict(self.streak_other_bad), dict(self.counts)
        g.log = list(self.log)
        return g

    def _count(self, key: str) -> None:
        self.counts[key] = self.counts.get(key, 0) + 1

    def check(
        self, t: float, y: np.ndarray, S: np.ndarray, s_inv: np.ndarray, blocks: list[Block]
    ) -> Decision:
        cfg = self.cfg
        n = len(y)
        dec = Decision(np.ones(n, dtype=bool), np.ones(n), [], kalman.mahalanobis2(y, s_inv))
        if not cfg.gate or dec.d2 <= self.chi_gate[n]:
            for b in blocks:
                self.consecutive[b.name] = 0
            return dec
        d2s = {
            b.name: kalman.mahalanobis2(
                y[b.rows], self.inverse(S[np.ix_(b.rows, b.rows)], dtype=self.dtype)
            )
            for b in blocks
        }
        for b in blocks:
            nb = len(b.rows)
            d2 = d2s[b.name]
            others = [d for k, d in d2s.items() if k != b.name]
            other_bad = any(not d <= self.chi_gate[3] for d in others)
            if other_bad:
                self.streak_other_bad[b.name] = True
            cons = self.consecutive.get(b.name, 0)
            action = "ok"
            if d2 <= self.chi_gate[nb] or not np.isfinite(d2):
                self.consecutive[b.name] = 0
            elif d2 <= self.chi_rej[nb]:
                dec.r_scale[b.rows] = d2 / self.chi_gate[nb]
                self._count(f"deweighted_{b.name}")
                self.consecutive[b.name] = 0
                action = "deweighted"
            else:
                if cons == 0:
                    self.streak_start[b.name] = t
                    self.streak_other_bad[b.name] = other_bad
                lasting = cons >= cfg.max_rejections
                corroborated = (
                    self.streak_other_bad.get(b.name, False)
                    or not others
                    or t - self.streak_start[b.name] >= cfg.max_rejection_time
                )
                if lasting and corroborated:
                    dec.resets.append((b, np.asarray(y[b.rows], dtype=float)))
                    self._count("resets")
                    self.consecutive[b.name] = 0
                    action = "reset"
                else:
                    self.consecutive[b.name] = cons + 1
                    self._count(f"rejected_{b.name}")
                    dec.keep[b.rows] = False
                    action = "rejected"
            self.log.append((t, b.name, float(d2), action))
        return dec

    def outlier(self, d2: float, dof: int) -> bool:
        """A pseudo-measurement beyond the rejection bound (skidding, a lost filter)."""
        return d2 > self.chi_rej[dof]
