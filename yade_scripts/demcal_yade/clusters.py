"""Connectivity of particles over bonds: the connected clusters and their sizes (no yade import)."""


def clusters(particle_ids, bonds_alive):
    """Connected components of particles (lists of sphere ids) over intact bonds; sizes, largest first."""
    owner = {}
    for n, ids in enumerate(particle_ids):
        for i in ids:
            owner[i] = n
    parent = list(range(len(particle_ids)))

    def find(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    for i1, i2 in bonds_alive:
        a, b = find(owner[i1]), find(owner[i2])
        if a != b:
            parent[a] = b
    sizes = {}
    for n in range(len(particle_ids)):
        r = find(n)
        sizes[r] = sizes.get(r, 0) + 1
    return sorted(sizes.values(), reverse=True)
