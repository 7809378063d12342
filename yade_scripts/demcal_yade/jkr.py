"""JKR theory (Johnson, Kendall & Roberts 1971) in closed form, no YADE needed.

Used two ways: the pull-off force that our YADE adhesion model applies, and the reference curve
against which that model's error is measured (tests/physics and the README state the figures).
Notation: R* effective radius, E* effective modulus (1/E* = (1-v1^2)/E1 + (1-v2^2)/E2),
gamma the surface energy of the calibration (J/m^2). EDEM's manual defines the pull-off force as
1.5 pi gamma R*; the classic JKR pull-off is 1.5 pi w R* with w the work of adhesion. We take the
pull-off as the defining figure (the issue's target), i.e. w = gamma in the formulas below.
"""
import math


def pull_off_force(gamma, r_eff):
    """|F| needed to separate two spheres (force-controlled), EDEM/JKR: 1.5 pi gamma R*."""
    return 1.5 * math.pi * gamma * r_eff


def effective_modulus(e1, nu1, e2, nu2):
    return 1.0 / ((1 - nu1 ** 2) / e1 + (1 - nu2 ** 2) / e2)


def force_at_contact_radius(a, gamma, r_eff, e_eff):
    """JKR normal force (repulsive > 0) and overlap for contact radius a."""
    w = gamma
    force = 4 * e_eff * a ** 3 / (3 * r_eff) - math.sqrt(8 * math.pi * w * e_eff * a ** 3)
    overlap = a ** 2 / r_eff - math.sqrt(2 * math.pi * w * a / e_eff)
    return force, overlap


def curve(gamma, r_eff, e_eff, n=400, a_max_factor=3.0):
    """(overlap, force) samples of the JKR loading/unloading branch, from the neck (overlap < 0,
    force-controlled pull-off point and beyond) up to a contact radius a_max_factor * a0."""
    a0 = (9 * math.pi * gamma * r_eff ** 2 / (2 * e_eff)) ** (1 / 3)  # zero-load contact radius
    out = []
    for k in range(1, n + 1):
        a = a0 * a_max_factor * k / n
        f, d = force_at_contact_radius(a, gamma, r_eff, e_eff)
        out.append((d, f))
    return out


def equilibrium_overlap(gamma, r_eff, e_eff):
    """Overlap at zero external load (a = a0)."""
    a0 = (9 * math.pi * gamma * r_eff ** 2 / (2 * e_eff)) ** (1 / 3)
    return force_at_contact_radius(a0, gamma, r_eff, e_eff)[1]
