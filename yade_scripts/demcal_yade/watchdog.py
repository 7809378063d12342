"""Stops a run that diverges, and measures how close it is to rest.

Checked every `check_every` steps by a PyRunner:
  - NaN or inf in any position or velocity                        -> "diverged: NaN"
  - kinetic energy above `blowup_factor` x the potential energy the particles could release by
    falling to the floor (no physical flow can exceed that)        -> "diverged: kinetic-energy blow-up"
  - a particle outside the domain (beyond `domain_radius` from the axis, below the floor by more
    than a radius, or above `domain_top`)                          -> "particles left the domain"
A tripped check pauses YADE and is re-raised by `raise_if_tripped()` as SimulationFailed.
"""
import math

from .bodies import dynamic_bodies
from .io import SimulationFailed


class Watchdog:
    def __init__(self, gravity, domain_radius, domain_top, blowup_factor=2.0, check_every=200):
        self.g = abs(gravity)
        self.domain_radius = domain_radius
        self.domain_top = domain_top
        self.blowup_factor = blowup_factor
        self.check_every = check_every
        self.reason = None
        self.energy_ceiling = None
        self.energy_scale = None   # m g d: the energy of lifting every particle by one diameter

    def calibrate(self, mean_diameter):
        bodies = dynamic_bodies()
        mass = sum(b.state.mass for b in bodies)
        self.energy_ceiling = self.blowup_factor * sum(b.state.mass * self.g * max(b.state.pos[2], 0)
                                                        for b in bodies) + 1e-30
        self.energy_scale = mass * self.g * mean_diameter

    def engine(self):
        import __main__
        from yade import PyRunner
        __main__._demcal_watchdog = self.check
        return PyRunner(command="_demcal_watchdog()", iterPeriod=self.check_every, label="demcalWatchdog")

    def moving_fraction(self, speed):
        """Fraction of the pile's particles faster than `speed`. The pile is the particles that
        touch another particle; a lone sphere rolling out over the floor is not part of it (the
        lab's photo and line fit ignore it too) and may take long to stop."""
        from yade import O
        owner = {}
        for b in O.bodies:
            if b is not None and b.isClumpMember:
                owner[b.id] = b.clumpId
        particle_ids = {b.id for b in dynamic_bodies()}
        in_pile = set()
        for i in O.interactions:
            if not i.isReal:
                continue
            a, c = owner.get(i.id1, i.id1), owner.get(i.id2, i.id2)
            if a in particle_ids and c in particle_ids and a != c:
                in_pile.add(a)
                in_pile.add(c)
        if not in_pile:
            return 1.0
        fast = sum(1 for bid in in_pile if O.bodies[bid].state.vel.norm() > speed)
        return fast / len(in_pile)

    def kinetic_ratio(self):
        from yade import utils
        return utils.kineticEnergy() / self.energy_scale

    def check(self):
        from yade import O, utils
        if self.reason:
            return
        for b in dynamic_bodies():
            p, v = b.state.pos, b.state.vel
            if not all(math.isfinite(c) for c in (p[0], p[1], p[2], v[0], v[1], v[2])):
                self.trip(f"diverged: NaN/inf in the state of body {b.id} at step {O.iter}")
                return
            if math.hypot(p[0], p[1]) > self.domain_radius or p[2] < -0.01 * self.domain_radius \
                    or p[2] > self.domain_top:
                self.trip(f"particles left the domain: body {b.id} at ({p[0]:.3g}, {p[1]:.3g}, "
                          f"{p[2]:.3g}) m, step {O.iter}")
                return
        ek = utils.kineticEnergy()
        if not math.isfinite(ek) or ek > self.energy_ceiling:
            self.trip(f"diverged: kinetic-energy blow-up ({ek:.3g} J > {self.energy_ceiling:.3g} J, "
                      f"the most the fall could release x{self.blowup_factor}) at step {O.iter}; "
                      f"time step too large?")

    def trip(self, reason):
        from yade import O
        self.reason = reason
        O.pause()

    def raise_if_tripped(self):
        if self.reason:
            raise SimulationFailed(self.reason)
