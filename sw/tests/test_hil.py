"""ncu.hil without a simulator: the processor's program with the cores replaced by
their models behind the same word-level interface (frames as on FSL0 / FSL1, record
bytes as written to the TX FIFO) must give the all-software run bit for bit; a fault
in a "core" must show up in the comparison."""

from dataclasses import replace

import numpy as np

from ncu import hil, linalg, navrecord, simulate, wavelet
from ncu.nav import Denoise, NavConfig


class ModelProcessor:
    """hil.Processor on the bit-true models, at the word level."""

    def __init__(self, corrupt_inverse: bool = False) -> None:
        self.records: list[bytes] = []
        self.corrupt = corrupt_inverse

    def matinv(self, words: list[int]) -> tuple[list[int], int]:
        inv, status = linalg.gauss_jordan_inv_status(linalg.from_words(words).reshape(6, 6))
        out = linalg.to_words(inv)
        if self.corrupt:
            out[7] ^= 1  # one ulp in one entry
        return out, status

    def dwt(self, header: int, samples: list[int]) -> tuple[list[int], int]:
        x = np.array([s - (1 << 32) if s >= 1 << 31 else s for s in samples])
        frame = wavelet.core_frame(header, x)
        return [d for d, _ in frame[:-1]], frame[-1][0]

    def write_record(self, data: bytes) -> None:
        self.records.append(data)


def _job() -> hil.HilJob:
    ds = hil.segment(simulate.SCENARIOS["kingston"](), 8.0, 6.0)
    cfg = replace(NavConfig(), denoise=Denoise(model="fixed"))
    return hil.HilJob(ds, cfg, [(2.0, 2.0)], None, 50, "kingston part")


def test_models_behind_the_interface_equal_the_software_run() -> None:
    job = _job()
    proc = ModelProcessor()
    run = hil.navigate(job, proc)
    assert run.inverses.get("frames", 0) > 0 and run.denoised.get("frames", 0) > 0
    assert hil.compare(run.result, hil.software_run(job)) == []
    assert proc.records == run.records
    assert len(run.records) == -(-len(run.result.t) // job.record_every)
    recs = [navrecord.decode(r) for r in run.records]
    assert recs[0].t == run.result.t[0] and recs[1].t == run.result.t[job.record_every]
    assert any(r.status & navrecord.STATUS_OUTAGE for r in recs)


def test_a_wrong_inverse_is_seen() -> None:
    job = _job()
    run = hil.navigate(job, ModelProcessor(corrupt_inverse=True))
    assert hil.compare(run.result, hil.software_run(job))
