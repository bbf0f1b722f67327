"""What the controller sees: the state with Gaussian sensor noise, some ticks old.

The joint angles and the pitch, and their rates, are measured with zero-mean Gaussian noise
(:class:`~runlab.biped.options.SimOptions`: ``encoder_noise``, ``imu_noise`` and their
rates); the hip position and velocity are seen exactly (a state estimator's job, not
modelled). At each control tick the loop takes a sample; the controller acts on the one
taken ``sensor_delay`` ticks before (or the first one, in the first ticks). A contact event
is seen at once, with a fresh sample.

All the noise comes from one stream: row ``k`` of :attr:`Sensing.noise` is the ``k``-th
measurement's 14 standard normals (7 for ``q``, then 7 for ``v``), drawn in order from
``numpy.random.default_rng(sensor_seed)``, whoever takes it: a tick in the compiled loop
(:func:`sample_tick`) or an event in Python (:meth:`Sensing.measure`). The same seed gives
the same run on every engine.
"""

from __future__ import annotations

import numpy as np

from runlab._jit import jit
from runlab.biped.coordinates import NQ
from runlab.layout import layout

#: The stream's state ``st``: the next unused row of the noise, the samples taken at ticks,
#: and the index of the latest tick's sample.
STREAM = layout("NoiseStream", next=1, ticks=1, last=1)


@jit
def measure(q, v, sd, noise, st):
    """One noisy sample ``(q, v)`` from the stream's next row (advances ``st``)."""
    i = int(st[STREAM.next])
    st[STREAM.next] = i + 1
    n = q.shape[0]
    qs = np.empty(n)
    vs = np.empty(n)
    for k in range(n):
        qs[k] = q[k] + sd[k] * noise[i, k]
        vs[k] = v[k] + sd[n + k] * noise[i, n + k]
    return qs, vs


@jit
def sample_tick(q, v, sd, noise, st, samples):
    """The sample of a control tick, kept in ``samples`` (one row per tick)."""
    qs, vs = measure(q, v, sd, noise, st)
    k = int(st[STREAM.ticks])
    n = q.shape[0]
    for j in range(n):
        samples[k, j] = qs[j]
        samples[k, n + j] = vs[j]
    st[STREAM.last] = k
    st[STREAM.ticks] = k + 1


@jit
def seen(delay, st, samples):
    """The sample the controller acts on: the one ``delay`` ticks before the latest."""
    i = max(int(st[STREAM.last]) - delay, 0)
    n = samples.shape[1] // 2
    return samples[i, :n].copy(), samples[i, n:].copy()


class Sensing:
    """The sensors of one run: their noise stream and the samples taken at ticks.

    Parameters
    ----------
    opt
        The :class:`~runlab.biped.options.SimOptions` (noise, delay, seed).
    ticks
        The most control ticks the run can take.
    """

    def __init__(self, opt, ticks: int) -> None:
        self.exact = opt.exact_sensing
        self.delay = int(opt.sensor_delay)
        self.sd = np.array([0.0, 0.0, opt.imu_noise] + [opt.encoder_noise] * 4
                           + [0.0, 0.0, opt.imu_rate_noise] + [opt.encoder_rate_noise] * 4)
        self._rng = np.random.default_rng(opt.sensor_seed)
        self.st = np.zeros(STREAM.size)
        rows = 0 if self.exact else ticks + 16
        self.noise = self._rng.standard_normal((rows, 2 * NQ))
        self.samples = np.zeros((0 if self.exact else ticks, 2 * NQ))

    def reserve(self, rows: int) -> None:
        """Make sure the stream has ``rows`` unused rows (drawing on, in order)."""
        if self.exact:
            return
        short = rows - (self.noise.shape[0] - int(self.st[STREAM.next]))
        if short > 0:
            more = self._rng.standard_normal((max(short, self.noise.shape[0]), 2 * NQ))
            self.noise = np.concatenate([self.noise, more])

    def measure(self, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """A fresh sample (an event's); the state itself with exact sensing."""
        if self.exact:
            return q, v
        self.reserve(1)
        return measure(q, v, self.sd, self.noise, self.st)

    def tick(self, q: np.ndarray, v: np.ndarray) -> None:
        """Take a control tick's sample (nothing to keep with exact sensing)."""
        if not self.exact:
            self.reserve(1)
            sample_tick(q, v, self.sd, self.noise, self.st, self.samples)

    def seen(self, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """What the controller acts on at the current tick (the true state with exact
        sensing)."""
        if self.exact or self.st[STREAM.ticks] == 0:
            return q, v
        return seen(self.delay, self.st, self.samples)
