"""What kinetic theory predicts for a gas of hard discs (d = 2), elastic or
granular: pure functions, each with its reference, for the scenes and tests
to set beside what the engine measures (docs/study.md tabulates the two).

Conventions: discs of diameter sigma and mass m, n discs per unit area,
packing fraction eta = n pi sigma^2 / 4, normal restitution xi, and the
granular temperature T with k = 1, so that a disc's mean kinetic energy is T
(two degrees of freedom). A cooling rate zeta is defined by dT/dt = -zeta T.
"""

import math


def contact_value(packing):
    """Henderson's pair correlation at contact of hard discs,
    chi(eta) = (1 - 7 eta / 16) / (1 - eta)^2 (Henderson, Mol. Phys. 30, 971, 1975)."""
    return (1.0 - 7.0 * packing / 16.0) / (1.0 - packing) ** 2


def compressibility(packing):
    """Henderson's equation of state of hard discs, Z = PA / NkT = (1 + eta^2 / 8) / (1 - eta)^2,
    the same as 1 + 2 eta chi(eta)."""
    return (1.0 + packing**2 / 8.0) / (1.0 - packing) ** 2


def packing_of(density, sigma):
    """The packing fraction of n discs of diameter sigma per unit area."""
    return density * math.pi * sigma**2 / 4.0


def collision_frequency(density, sigma, kT, mass):
    """Enskog's collisions per disc and unit time, 2 n sigma chi sqrt(pi kT / m)
    (2 x pair collisions / N per unit time; Chapman and Cowling, in d = 2)."""
    return 2.0 * density * sigma * contact_value(packing_of(density, sigma)) * math.sqrt(math.pi * kT / mass)


def sonine_a2(xi):
    """The fourth cumulant a2 = <c^4> / (2 <c^2>^2) - 1 of the homogeneous
    cooling state's velocities in the first Sonine approximation, d = 2:
    16 (1 - xi)(1 - 2 xi^2) / (57 - 25 xi + 30 xi^2 (1 - xi)) (van Noije and
    Ernst, Granular Matter 1, 57, 1998, the d-dimensional form at d = 2)."""
    return 16.0 * (1.0 - xi) * (1.0 - 2.0 * xi**2) / (57.0 - 25.0 * xi + 30.0 * xi**2 * (1.0 - xi))


def cooling_rate(xi, density, sigma, kT, mass, a2=None):
    """Enskog's cooling rate of hard discs, zeta = sqrt(pi) (1 - xi^2) n sigma
    chi(eta) sqrt(T / m) (1 + 3 a2 / 16), with a2 the Sonine value unless given
    (van Noije and Ernst 1998; Brilliantov and Poeschel, Kinetic Theory of
    Granular Gases, 2004, for d = 2)."""
    a2 = sonine_a2(xi) if a2 is None else a2
    chi = contact_value(packing_of(density, sigma))
    return math.sqrt(math.pi) * (1.0 - xi**2) * density * sigma * chi * math.sqrt(kT / mass) * (1.0 + 3.0 * a2 / 16.0)


def haff_temperature(t, t0, kT0, zeta0):
    """Haff's law: the temperature at time t of a gas at kT0 at time t0 cooling
    at zeta0 there (zeta proportional to sqrt(T)): kT0 / (1 + zeta0 (t - t0) / 2)^2."""
    return kT0 / (1.0 + 0.5 * zeta0 * (t - t0)) ** 2


def reduced_cooling_rate(xi, packing, a2):
    """zeta* = zeta / nu0, nu0 = n T / eta0 with eta0 = sqrt(m T / pi) / (2 sigma)
    the elastic viscosity of dilute discs: (1 / 2) chi (1 - xi^2)(1 + 3 a2 / 16)
    in d = 2 (the cooling_rate over nu0)."""
    return 0.5 * contact_value(packing) * (1.0 - xi**2) * (1.0 + 3.0 * a2 / 16.0)


def shear_viscosity(xi, packing, a2=None):
    """Enskog's shear viscosity of granular discs over the dilute elastic one,
    eta* = eta / eta0, in the first Sonine approximation (Garzo and Dufty, Phys.
    Rev. E 59, 5895, 1999, set to d = 2; dilute, the Boltzmann value of Brey,
    Dufty, Kim and Santos, Phys. Rev. E 58, 4638, 1998):
    the kinetic part eta_k* = [1 - (1 + xi)(1 - 3 xi) eta chi / 4] / (nu* - zeta* / 2),
    nu* = chi (7 - 3 xi)(1 + xi)(1 - a2 / 32) / 8 the relaxation of the
    pressure tensor (which competes with the cooling zeta* it is measured
    against), carried across collisions as eta_k* [1 + eta chi (1 + xi) / 2],
    and half the collisional bulk viscosity, (4 / pi) eta^2 chi (1 + xi)(1 - a2 / 16).
    Elastic, it is Enskog's eta0 [1 / chi + 2 eta + (1 + 8 / pi) chi eta^2] (Gass 1971)."""
    a2 = sonine_a2(xi) if a2 is None else a2
    chi = contact_value(packing)
    relaxation = chi * (7.0 - 3.0 * xi) * (1.0 + xi) * (1.0 - a2 / 32.0) / 8.0
    kinetic = (1.0 - 0.25 * (1.0 + xi) * (1.0 - 3.0 * xi) * packing * chi) / (
        relaxation - 0.5 * reduced_cooling_rate(xi, packing, a2)
    )
    bulk = 8.0 / math.pi * packing**2 * chi * (1.0 + xi) * (1.0 - a2 / 16.0)
    return kinetic * (1.0 + 0.5 * packing * chi * (1.0 + xi)) + 0.5 * bulk


def critical_length(xi, density, sigma, a2=None):
    """The side L_c of the largest periodic box in which a cooling gas of discs
    stays homogeneous. Its longest shear wave, k = 2 pi / L, decays at nu k^2
    (nu = eta / (m n), the kinematic viscosity) while the thermal speed it is
    measured against falls at zeta / 2; the two balance at k_c^2 = m n zeta /
    (2 eta) (Brey, Ruiz-Montero and Cubero, Phys. Rev. E 54, 3664, 1996). With
    eta = eta0 eta* and zeta = zeta* n T / eta0 both go as sqrt(T), so L_c does
    not change as the gas cools: k_c sigma = n sigma^2 sqrt(2 pi zeta* / eta*),
    L_c = 2 pi / k_c. The shear wave is the first to go: the heat mode's L_c is
    1.5-1.8 times longer (dilute, xi = 0.7-0.9)."""
    a2 = sonine_a2(xi) if a2 is None else a2
    packing = packing_of(density, sigma)
    ratio = reduced_cooling_rate(xi, packing, a2) / shear_viscosity(xi, packing, a2)
    return 2.0 * math.pi / (density * sigma**2 * math.sqrt(2.0 * math.pi * ratio)) * sigma


def shear_growth(xi, side, critical):
    """The growth of the longest shear wave's amplitude over the thermal speed
    in a box of `side`, per unit of ln(T0 / T), the gas's cooling:
    s / zeta = (1 - (L_c / L)^2) / 2 (see critical_length): positive in a box
    wider than L_c, -3 / 2 in one half as wide."""
    return 0.5 * (1.0 - (critical / side) ** 2)


def mixture_contact_values(packing, sigmas, fractions):
    """chi_ij at contact of a binary mixture of discs (Jenkins and Mancini, J.
    Appl. Mech. 54, 27, 1987): 1 / (1 - eta) + (9 / 16) eta / (1 - eta)^2
    sigma_i sigma_j M1 / (sigma_ij M2), with M_k = sum_i x_i sigma_i^k and
    sigma_ij = (sigma_i + sigma_j) / 2; Henderson's chi for equal discs."""
    m1 = sum(x * s for x, s in zip(fractions, sigmas))
    m2 = sum(x * s**2 for x, s in zip(fractions, sigmas))

    def chi(si, sj):
        size_term = si * sj * m1 / (0.5 * (si + sj) * m2)
        return 1.0 / (1.0 - packing) + 9.0 / 16.0 * packing / (1.0 - packing) ** 2 * size_term

    return [[chi(si, sj) for sj in sigmas] for si in sigmas]


def partial_cooling_rates(xi, density, masses, sigmas, fractions, temperatures):
    """Each species' cooling rate zeta_i = -d ln T_i / dt in a mixture of discs
    whose velocities are Maxwellian at each species' own temperature (the
    leading Sonine order of Garzo and Dufty, Phys. Rev. E 60, 5706, 1999; the
    Enskog rate between species i and j has chi_ij): in d = 2,
    zeta_i = 2 sqrt(2 pi) sum_j n_j chi_ij sigma_ij mu_ji (1 + xi) s_ij^(1/2)
    [1 - mu_ji (1 + xi) / 2 x m_i s_ij / T_i], s_ij = T_i / m_i + T_j / m_j,
    mu_ji = m_j / (m_i + m_j). One species: Haff's sqrt(pi)(1 - xi^2) n sigma chi sqrt(T / m)."""
    packing = sum(packing_of(density * x, s) for x, s in zip(fractions, sigmas))
    chi = mixture_contact_values(packing, sigmas, fractions)
    k = range(len(masses))
    rates = []
    for i in k:
        rate = 0.0
        for j in k:
            s = temperatures[i] / masses[i] + temperatures[j] / masses[j]
            mu = masses[j] / (masses[i] + masses[j])
            rate += (
                density
                * fractions[j]
                * chi[i][j]
                * 0.5
                * (sigmas[i] + sigmas[j])
                * mu
                * (1.0 + xi)
                * math.sqrt(s)
                * (1.0 - 0.5 * mu * (1.0 + xi) * masses[i] * s / temperatures[i])
            )
        rates.append(2.0 * math.sqrt(2.0 * math.pi) * rate)
    return rates


def temperature_ratio(xi, density, masses, sigmas, fractions):
    """T_2 / T_1 in the homogeneous cooling state of a binary mixture: the
    ratio at which both species cool at the same rate (Garzo and Dufty 1999,
    at their leading Sonine order: see partial_cooling_rates). Elastic: 1."""
    from scipy.optimize import brentq

    def gap(log_ratio):
        zeta1, zeta2 = partial_cooling_rates(xi, density, masses, sigmas, fractions, (1.0, math.exp(log_ratio)))
        return zeta1 - zeta2

    if xi == 1.0:
        return 1.0
    return math.exp(brentq(gap, -20.0, 20.0, xtol=1e-14))


# ---- an atmosphere: discs in uniform gravity above a floor at temperature T ----


def barometric_density(heights, column, scale_height, bottom, top):
    """The dilute limit's density of centres at `heights`: n(y) = n0 exp(-(y - bottom) / H), H = kT / m g
    the scale height, normalised to `column` centres per unit width between `bottom` and `top` (the
    lowest and highest a centre can be: a radius above the floor and below the ceiling)."""
    import numpy as np

    depth = top - bottom
    n0 = column / (scale_height * -math.expm1(-depth / scale_height))
    return n0 * np.exp(-(np.asarray(heights) - bottom) / scale_height)


def henderson_potential(packing):
    """The chemical potential of hard discs over kT, up to a constant, in the ideal part and Henderson's
    excess: mu / kT = ln eta + 9 / 8 (1 - eta) - 7/8 ln(1 - eta) + Z(eta). It is the integral of
    (1 / n) d(n Z) / dn, so that hydrostatic balance, dp / dy = -m g n with p = n kT Z, reads
    mu(eta(y)) / kT + y / H = const (H = kT / m g). Takes numpy arrays."""
    import numpy as np

    packing = np.asarray(packing)
    return (
        np.log(packing)
        + 9.0 / (8.0 * (1.0 - packing))
        - 7.0 / 8.0 * np.log1p(-packing)
        + (1.0 + packing**2 / 8.0) / (1.0 - packing) ** 2
    )


def henderson_packing(level):
    """The packing fraction whose henderson_potential is `level` (an array): it rises from -inf at 0 to
    +inf at 1, so bisection on ln eta finds it (to 1e-14 relative)."""
    import numpy as np

    low = np.full(np.shape(level), math.log(1e-300))
    high = np.full(np.shape(level), math.log1p(-1e-15))
    for _ in range(120):
        middle = 0.5 * (low + high)
        above = henderson_potential(np.exp(middle)) > level
        high, low = np.where(above, middle, high), np.where(above, low, middle)
    return np.exp(0.5 * (low + high))


def hydrostatic_density(heights, column, scale_height, sigma, bottom, top):
    """The density of centres at `heights` of discs of diameter sigma in hydrostatic balance in
    gravity (scale height H = kT / m g) at one temperature, with Henderson's equation of state in each
    layer (the local density approximation), `column` centres per unit width between `bottom` and
    `top`: eta(y) solves mu(eta) = C - y / H (henderson_potential), C such that the column holds
    them all. Neglects the layering a dense fluid shows within a few diameters of a wall."""
    import numpy as np
    from scipy.optimize import brentq

    area = math.pi * sigma**2 / 4.0  # a disc's: eta = n area
    # The column's integral, over where the discs are: at most a packing of 0.5's height of them and 40
    # scale heights above (beyond, exp(-40) of the gas), 200 points to the scale height.
    span = min(top - bottom, column * area / 0.5 + 40.0 * scale_height)
    grid = np.linspace(bottom, bottom + span, min(max(4001, int(200 * span / scale_height) + 1), 400_001))

    def held(c):
        return np.trapezoid(henderson_packing(c - grid / scale_height), grid) / area - column

    # Ideal discs would hold the column at C = `dilute`; Henderson's hold fewer at any C, so C lies above,
    # and (held rising with C) below the first of `dilute` + 2^k that holds too many.
    dilute = math.log(column * area / scale_height) + bottom / scale_height
    high = dilute + 1.0
    while held(high) < 0.0:
        high = dilute + 2.0 * (high - dilute)
    c = brentq(held, dilute - 1.0, high, xtol=1e-12)
    return henderson_packing(c - np.asarray(heights) / scale_height) / area
