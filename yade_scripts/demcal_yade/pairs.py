"""Material-pair naming shared by every mechanism: a pair is the two names sorted, joined by '-'.

'RRS'/'RHB'/'steel' give 'RHB-RRS', 'RRS-RRS', 'RRS-steel' ... the keys used in Table 1 of the paper.
"""


def pair_key(a: str, b: str) -> str:
    return "-".join(sorted((a, b)))


def required_pairs(particle_materials, wall_materials):
    """Every pair that can touch: particle-particle (incl. self) and particle-wall."""
    names = sorted(particle_materials)
    keys = set()
    for i, a in enumerate(names):
        for b in names[i:]:
            keys.add(pair_key(a, b))
        for w in wall_materials:
            keys.add(pair_key(a, w))
    return sorted(keys)


def check_pairs(pairs: dict, particle_materials, wall_materials, fields):
    """Refuse a parameter set with a missing pair or field before YADE starts (YADE would abort)."""
    missing = [k for k in required_pairs(particle_materials, wall_materials) if k not in pairs]
    if missing:
        raise ValueError(f"pairs: missing contact pair(s) {missing}; every particle-particle and "
                         f"particle-wall pair needs {sorted(fields)}")
    for key, values in pairs.items():
        lack = [f for f in fields if f not in values]
        if lack:
            raise ValueError(f"pairs.{key}: missing field(s) {lack}")
