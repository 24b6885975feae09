"""The point budget's split by mass, redone in numpy for the tests (test_mpi.py,
test_mpi_composite.py): metropolis::ShareByMass of Filters/Core/PointShare.h."""
import numpy as np


def largest_remainder(masses, points):
    """metropolis::ShareByMass in numpy: floor of points m_i / M, the rest one each to the
    largest fractional parts (ties to the lower index), in the same floating order."""
    masses = [m if np.isfinite(m) and m > 0.0 else 0.0 for m in masses]
    total = 0.0
    for m in masses:
        total += m
    counts = [0] * len(masses)
    if not total > 0.0 or points == 0:
        return counts
    fractions = []
    for i, m in enumerate(masses):
        exact = float(points) * (m / total)
        counts[i] = int(np.floor(exact))
        if m > 0.0:
            fractions.append((exact - np.floor(exact), i))
    fractions.sort(key=lambda f: -f[0])     # stable: equal fractions keep index order
    k = 0
    while sum(counts) < points:
        counts[fractions[k % len(fractions)][1]] += 1
        k += 1
    return counts
