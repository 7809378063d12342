"""Viscous relaxation of the normal contact force under sustained load (the 60 s hold).

A contact that has carried load for a time t has its Hertz coefficient relaxed as a standard
linear solid (Zener) relaxes its modulus:

    kno(t) = kno0 * (1 - alpha * (1 - exp(-t / tau)))

so at constant overlap the normal force decays from F0 to (1 - alpha) F0 with time constant tau:
the force decay during the hold that a ram held still records. alpha (0..1) is the relaxed share,
tau (s) the relaxation time. The one-element standard linear solid (a spring beside a Maxwell
element) is the textbook viscoelastic model of plant materials (Mohsenin 1986, Physical
properties of plant and animal materials); compacted powders' relaxation at constant strain is
often fitted with Peleg & Moreyra's (1979, Powder Technol. 23, 277) normalised form instead, which
has the same start and plateau.

t is the mechanism's clock since the contact formed. By default the clock is simulated time
from `start_time` on (the probes). A script whose simulated phase stands for a longer lab phase
(the bending test's 0.05 s hold for the lab's 60 s) runs the clock on lab time: `freeze_clock()`
stops it (no relaxation), `run_clock(scale)` lets it advance `scale` lab seconds per simulated
second (scale = lab hold / simulated hold), so the state at the end of the simulated hold is the
law at the lab's hold time; tau and alpha are lab values either way. Why kno: none of YADE 2023.02a's laws relaxes the
normal force at constant displacement (Mindlin's betan, ViscElMat, FrictViscoMat hold it
constant); scaling kno does, and unloads without pulling back (decaying through adhesionForce
instead pulls back on unloading). The Hertz form of the force is kept (F = kno delta^1.5), so a
relaxed contact that is loaded further stays Hertzian with the relaxed coefficient: this is the
simple relaxation function, not a hereditary integral over the load history. One PyRunner every
`period` steps.
"""
import math

from . import Mechanism, register


@register("hold_relaxation")
class HoldRelaxation(Mechanism):

    def __init__(self, model, settings):
        super().__init__(model, settings)
        self.alpha = self.setting("alpha")
        self.tau = self.setting("tau")
        self.start_time = self.setting("start_time")
        self.period = int(settings.get("period", 10))
        if not 0.0 <= self.alpha < 1.0 or self.tau <= 0.0:
            raise ValueError("hold_relaxation: need 0 <= alpha < 1 and tau > 0")
        self.state = {}    # (id1, id2) -> [iterMadeReal, kno0, clock at birth]
        # clock(t) = lab0 + scale * max(t - origin, 0); origin None: simulated time from start_time
        self.origin, self.lab0, self.scale = None, 0.0, 1.0

    def clock(self, t):
        """The relaxation clock (s) at simulated time t."""
        origin = self.start_time if self.origin is None else self.origin
        return self.lab0 + self.scale * max(t - origin, 0.0)

    def _restart_clock(self, scale, now):
        """From simulated time `now` on the clock advances `scale` s per simulated s."""
        self.lab0, self.origin, self.scale = self.clock(now), now, float(scale)

    def freeze_clock(self):
        """From now on the clock stands still: contacts keep the relaxation they have, new ones
        stay unrelaxed."""
        from yade import O
        self._restart_clock(0.0, O.time)

    def run_clock(self, scale):
        """From now on the clock advances `scale` s per simulated s (lab time)."""
        from yade import O
        self.step()                # contacts present now are taken at the clock's current value
        self._restart_clock(scale, O.time)

    def relaxed_share(self, t):
        """1 - kno/kno0 after a time t under load."""
        return self.alpha * (1.0 - math.exp(-max(t, 0.0) / self.tau))

    def engines(self):
        import __main__
        from yade import PyRunner
        __main__._demcal_hold_relaxation = self.step
        return [PyRunner(command="_demcal_hold_relaxation()", iterPeriod=self.period,
                         initRun=True, label="demcalHoldRelaxation")]

    def step(self):
        from yade import O
        now = self.clock(O.time)
        state, seen = self.state, {}
        for i in O.interactions:
            if not i.isReal:
                continue
            key = (i.id1, i.id2)
            s = state.get(key)
            if s is None or s[0] != i.iterMadeReal:     # a new contact starts unrelaxed
                # kno0 None: not a Hertz contact (an agglomerate's CohFrict bond), left alone
                s = [i.iterMadeReal, getattr(i.phys, "kno", None), now]
            seen[key] = s
            if s[1] is None:
                continue
            i.phys.kno = s[1] * (1.0 - self.relaxed_share(now - s[2]))
        self.state = seen
