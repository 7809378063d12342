"""JKR theory (Johnson, Kendall & Roberts 1971) in closed form, no YADE needed.

Used two ways: the pull-off force that our YADE adhesion model applies, and the reference curve
against which that model's error is measured (tests/physics and docs/physics.md state the figures).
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


# --- the approximation YADE runs, and its error against JKR -------------------------------------

def hertz_coefficient(r_eff, e_eff):
    """kno of F = kno * overlap^1.5 (YADE's Mindlin: 4/3 E* sqrt(R*))."""
    return 4.0 / 3.0 * e_eff * math.sqrt(r_eff)


def model_force(overlap, gamma, r_eff, e_eff):
    """Normal force of our model: Hertz minus the constant JKR pull-off, zero once apart."""
    if overlap <= 0:
        return 0.0
    return hertz_coefficient(r_eff, e_eff) * overlap ** 1.5 - pull_off_force(gamma, r_eff)


def approximation_errors(gamma, r_eff, e_eff, n=20000):
    """How the constant-pull-off model differs from JKR for one contact.

    Returns pull-off force (both), zero-load overlap (both), and the work needed to separate a
    contact from zero load (displacement-controlled, i.e. through the JKR neck to the critical
    separation), with relative errors model/JKR - 1.
    """
    f_po = pull_off_force(gamma, r_eff)
    kno = hertz_coefficient(r_eff, e_eff)
    d_eq_model = (f_po / kno) ** (2.0 / 3.0)
    work_model = 0.6 * f_po * d_eq_model          # integral of the attraction from d_eq to 0
    # JKR: from zero load (a = a0) down to a -> 0 along the displacement-controlled branch
    a0 = (9 * math.pi * gamma * r_eff ** 2 / (2 * e_eff)) ** (1 / 3)
    pts = [force_at_contact_radius(a0 * (1 - k / n), gamma, r_eff, e_eff) for k in range(n)]
    work_jkr = 0.0
    for (f1, d1), (f2, d2) in zip(pts, pts[1:]):
        work_jkr += -0.5 * (f1 + f2) * (d1 - d2)   # attraction (f < 0) times the opening (d falls)
    d_eq_jkr = equilibrium_overlap(gamma, r_eff, e_eff)
    min_force_jkr = min(f for f, _ in pts)
    return {
        "pull_off_model_N": f_po, "pull_off_jkr_N": -min_force_jkr,
        "zero_load_overlap_model_m": d_eq_model, "zero_load_overlap_jkr_m": d_eq_jkr,
        "separation_work_model_J": work_model, "separation_work_jkr_J": work_jkr,
        "zero_load_overlap_error": d_eq_model / d_eq_jkr - 1,
        "separation_work_error": work_model / work_jkr - 1,
    }
