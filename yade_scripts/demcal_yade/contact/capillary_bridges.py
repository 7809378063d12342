"""Liquid bridges between wet particles (the substrate's 5-7 % moisture), beside Hertz-Mindlin.

Force of one bridge of volume V between spheres at surface separation S >= 0 (attractive):

  willett     F = 2 pi R gamma cos(theta) / (1 + 2.1 S^ + 10 S^2),   S^ = (S/2) sqrt(R/V)
              (Willett, Adams, Johnson & Seville 2000, Langmuir 16, 9396: their closed-form fit)
  rabinovich  F = 2 pi R gamma cos(theta) / (1 + H/(2 d)),  d = (H/2)(-1 + sqrt(1 + 2V/(pi R H^2)))
              (Rabinovich, Esayanur & Moudgil 2005, Langmuir 21, 10992, without its second term,
              -2 pi R gamma sin(alpha) sin(theta + alpha), small at small filling angle alpha)

with R = 2 R1 R2/(R1 + R2) (Derjaguin's radius of the two spheres; R for equal ones). A bridge
forms when two spheres touch, acts while they overlap (then S = 0: the constant F(0) adds to
Hertz-Mindlin + JKR) and while they are apart, and ruptures at the critical distance of Lian,
Thornton & Adams 1993 (J. Colloid Interface Sci. 161, 138): S_c = (1 + theta/2) V^(1/3), theta in
rad. A ruptured bridge re-forms only at the next contact.

Bridge volume: `bridge_volume` (m^3) when given; otherwise from the moisture. A particle of solid
mass m holds water w/(1-w) m (w = wet-basis moisture content); a share `mobile_liquid_share` of it
is free to form bridges (straw and biochar absorb most of their water), spread over
`bridges_per_particle` bridges, so a bridge of spheres i, j holds
  V = share * w/(1-w) / rho_water * (m_i + m_j) / bridges_per_particle.

Why this route (docs/mechanisms.md): YADE's Hertz capillary law needs ten capillary table files
that Debian does not ship (without them it adds zero force) and recasts every sphere contact to
MindlinCapillaryPhys; the ViscElCap law has the right bridge forces but a linear contact, not
Hertz. So the bridges are kept in Python and their forces added with O.forces.addF by one
PyRunner between InteractionLoop and NewtonIntegrator (after the integrator a force is lost);
the contact law is left exactly as calibrated. Only sphere-sphere bridges (clump members
included); walls are not wetted.
"""
import math

from . import Mechanism, register

WATER_DENSITY = 1000.0


def derjaguin_radius(r1, r2):
    return 2.0 * r1 * r2 / (r1 + r2)


def bridge_force(law, separation, radius, volume, gamma, theta):
    """Attractive force (N, > 0) of a bridge at surface separation >= 0 (m); radius = R above."""
    f0 = 2.0 * math.pi * radius * gamma * math.cos(theta)
    s = max(float(separation), 0.0)
    if law == "willett":
        sh = 0.5 * s * math.sqrt(radius / volume)
        return f0 / (1.0 + 2.1 * sh + 10.0 * sh * sh)
    if law == "rabinovich":
        if s == 0.0:
            return f0
        d = 0.5 * s * (-1.0 + math.sqrt(1.0 + 2.0 * volume / (math.pi * radius * s * s)))
        return f0 / (1.0 + s / (2.0 * d))
    raise ValueError(f"capillary_bridges: law {law!r} is not willett or rabinovich")


def rupture_distance(volume, theta):
    """Lian et al. 1993: S_c = (1 + theta/2) V^(1/3)."""
    return (1.0 + 0.5 * theta) * volume ** (1.0 / 3.0)


def bridge_volume_from_moisture(moisture, share, per_particle, mass1, mass2):
    return share * moisture / (1.0 - moisture) / WATER_DENSITY * (mass1 + mass2) / per_particle


@register("capillary_bridges")
class CapillaryBridges(Mechanism):

    def __init__(self, model, settings):
        super().__init__(model, settings)
        self.law = str(settings["law"])   # every physical value comes from the venv (schema defaults)
        self.gamma = self.setting("surface_tension")
        self.theta = math.radians(self.setting("contact_angle_deg"))
        self.period = int(settings.get("formation_period", 10))
        self.bridges = {}          # (id1, id2) -> [r1, r2, R, V, S_c]
        self.ruptured = 0
        bridge_force(self.law, 0.0, 1.0, 1.0, 1.0, 0.0)   # refuse an unknown law up front

    def volume(self, b1, b2):
        if self.settings.get("bridge_volume") is not None:
            return float(self.settings["bridge_volume"])
        m1 = b1.material.density * 4.0 / 3.0 * math.pi * b1.shape.radius ** 3
        m2 = b2.material.density * 4.0 / 3.0 * math.pi * b2.shape.radius ** 3
        return bridge_volume_from_moisture(self.setting("moisture_content"),
                                           self.setting("mobile_liquid_share"),
                                           self.setting("bridges_per_particle"), m1, m2)

    def force_engines(self):
        import __main__
        from yade import PyRunner
        __main__._demcal_capillary = self.step
        return [PyRunner(command="_demcal_capillary()", iterPeriod=1, label="demcalCapillary")]

    def form_new(self):
        """Give every touching sphere pair without a bridge one."""
        from yade import O
        bodies = O.bodies
        for i in O.interactions:
            key = (i.id1, i.id2)
            if key in self.bridges or not i.isReal:
                continue
            b1, b2 = bodies[i.id1], bodies[i.id2]
            if type(b1.shape).__name__ != "Sphere" or type(b2.shape).__name__ != "Sphere":
                continue
            r1, r2 = b1.shape.radius, b2.shape.radius
            v = self.volume(b1, b2)
            self.bridges[key] = [r1, r2, derjaguin_radius(r1, r2), v, rupture_distance(v, self.theta)]

    def step(self):
        from yade import O
        if O.iter % self.period == 0:
            self.form_new()
        bodies, forces = O.bodies, O.forces
        law, gamma, theta = self.law, self.gamma, self.theta
        broken = []
        for (a, b), (r1, r2, radius, v, s_c) in self.bridges.items():
            d = bodies[b].state.pos - bodies[a].state.pos
            dist = d.norm()
            s = dist - r1 - r2
            if s > s_c:
                broken.append((a, b))
                continue
            f = d * (bridge_force(law, s, radius, v, gamma, theta) / dist)   # pulls a towards b
            forces.addF(a, f)
            forces.addF(b, -f)
        for k in broken:
            del self.bridges[k]
        self.ruptured += len(broken)
