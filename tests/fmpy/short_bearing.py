"""An independent Python reference for the short-bearing film force (docs/theory.md section 2).

Written from the formulas, not from the Rust code: the short-bearing pressure

    p(theta, z) = G(theta) (z^2 - L^2/4) / (2 h^3),
    G(theta) = 6 mu omega dh/dtheta + 12 mu dh/dt,
    h(theta) = c - e_x cos(theta) - e_y sin(theta),

integrated over the film zone of each model with composite Gauss-Legendre quadrature in the
bearing's Cartesian frame. With the z-integral done exactly (int (z^2 - L^2/4) dz = -L^3/6),

    F = -int int p n R dtheta dz = (R L^3 / 12) int_zone G(theta) n(theta) / h(theta)^3 dtheta.

The zones:
  * Sommerfeld: the full circle;
  * Guembel: the half circle psi in [0, pi] of the line-of-centres angle psi = theta - phi - pi,
    i.e. theta in [phi + pi, phi + 2 pi], phi = atan2(e_y, e_x) (+X at e = 0);
  * Dynamic: where the pressure is positive. G(theta) = A cos(theta) + B sin(theta) is a pure
    sinusoid, so G < 0 (p > 0) exactly on theta - alpha in (pi/2, 3 pi/2), alpha = atan2(B, A).

The closed forms of the paper's Eqs. 8-11 (Sommerfeld, Guembel, line-of-centres form) are here
too, so that the quadrature itself is checked against them.
"""

from dataclasses import dataclass

import numpy as np

TAU = 2.0 * np.pi

# Composite Gauss-Legendre: 48 panels of 24 nodes over any zone. The integrand's nearest
# complex singularity (h = 0) lies about sqrt(2 (1 - eps)) from the real axis, 0.2 rad at
# eps = 0.98, while a panel is at most 2 pi / 48 = 0.13 rad wide: the rule converges to
# rounding level (checked against the closed forms in test_short_bearing.py).
_PANELS = 48
_NODES, _WEIGHTS = np.polynomial.legendre.leggauss(24)


@dataclass(frozen=True)
class Bearing:
    """Geometry and lubricant [SI]."""

    D: float
    L: float
    c: float
    mu: float

    @property
    def R(self):
        return 0.5 * self.D


# The paper's bearing (Table 2), L/D = 0.5.
PAPER_BEARING = Bearing(D=0.020, L=0.010, c=20e-6, mu=0.0117)


def _gauss(a, b):
    """Nodes and weights of the composite rule on [a, b]."""
    edges = np.linspace(a, b, _PANELS + 1)
    half = 0.5 * np.diff(edges)
    mid = 0.5 * (edges[:-1] + edges[1:])
    theta = (mid[:, None] + half[:, None] * _NODES[None, :]).ravel()
    weights = (half[:, None] * _WEIGHTS[None, :]).ravel()
    return theta, weights


def squeeze_coefficients(bearing, e, v, omega):
    """A, B of G(theta) = A cos(theta) + B sin(theta)."""
    (ex, ey), (vx, vy) = e, v
    mu = bearing.mu
    # 6 mu omega (e_x sin - e_y cos) + 12 mu (-v_x cos - v_y sin)
    a = -6.0 * mu * omega * ey - 12.0 * mu * vx
    b = 6.0 * mu * omega * ex - 12.0 * mu * vy
    return a, b


def zone(model, bearing, e, v, omega):
    """(theta_start, theta_end) of the integrated film zone, theta_end > theta_start."""
    if model == "sommerfeld":
        return 0.0, TAU
    if model == "gumbel":
        phi = np.arctan2(e[1], e[0]) if (e[0] != 0.0 or e[1] != 0.0) else 0.0
        return phi + np.pi, phi + TAU
    if model == "dynamic":
        a, b = squeeze_coefficients(bearing, e, v, omega)
        alpha = np.arctan2(b, a)
        return alpha + 0.5 * np.pi, alpha + 1.5 * np.pi
    raise ValueError(f"no short-bearing model {model!r}")


def _integrand_parts(bearing, e, v, omega, theta):
    a, b = squeeze_coefficients(bearing, e, v, omega)
    cos, sin = np.cos(theta), np.sin(theta)
    g = a * cos + b * sin
    h = bearing.c - e[0] * cos - e[1] * sin
    return g, h, cos, sin


def force(model, bearing, e, v, omega):
    """Force of the film on the journal (F_x, F_y) [N]."""
    start, end = zone(model, bearing, e, v, omega)
    theta, w = _gauss(start, end)
    g, h, cos, sin = _integrand_parts(bearing, e, v, omega, theta)
    k = bearing.R * bearing.L**3 / 12.0
    q = w * g / h**3
    return np.array([k * np.sum(q * cos), k * np.sum(q * sin)])


def midplane_pressure(model, bearing, e, v, omega, theta):
    """p(theta, z = 0) = -G L^2 / (8 h^3) [Pa]."""
    g, h, _, _ = _integrand_parts(bearing, e, v, omega, theta)
    return -g * bearing.L**2 / (8.0 * h**3)


def max_pressure(model, bearing, e, v, omega):
    """Largest gauge pressure in the zone (0 if none is positive): a dense scan, then golden
    section on the bracket of the best sample."""
    start, end = zone(model, bearing, e, v, omega)
    theta = np.linspace(start, end, 20001)
    p = midplane_pressure(model, bearing, e, v, omega, theta)
    i = int(np.argmax(p))
    if p[i] <= 0.0:
        return 0.0
    lo, hi = theta[max(i - 1, 0)], theta[min(i + 1, len(theta) - 1)]
    ratio = 0.5 * (np.sqrt(5.0) - 1.0)

    def f(t):
        return float(midplane_pressure(model, bearing, e, v, omega, np.array([t]))[0])

    for _ in range(80):
        m1, m2 = hi - ratio * (hi - lo), lo + ratio * (hi - lo)
        if f(m1) < f(m2):
            lo = m1
        else:
            hi = m2
    return max(float(np.max(p)), f(0.5 * (lo + hi)))


def coefficients(model, bearing, e, v, omega):
    """K = -dF/de and C = -dF/dv by central differences of `force` (2x2 each)."""
    eps = np.hypot(*e) / bearing.c
    de = 1e-6 * bearing.c * max(1.0 - eps, 1e-3)
    speed = max(np.hypot(*v), bearing.c * max(abs(omega), 1.0))
    dv = 1e-6 * speed
    k = np.zeros((2, 2))
    c = np.zeros((2, 2))
    for j in range(2):
        step = np.eye(2)[j]
        k[:, j] = -(
            force(model, bearing, np.add(e, de * step), v, omega)
            - force(model, bearing, np.subtract(e, de * step), v, omega)
        ) / (2.0 * de)
        c[:, j] = -(
            force(model, bearing, e, np.add(v, dv * step), omega)
            - force(model, bearing, e, np.subtract(v, dv * step), omega)
        ) / (2.0 * dv)
    return k, c


def line_of_centres(bearing, e, v):
    """eps, eps_dot, phi, phi_dot from the Cartesian e, v (e != 0)."""
    (ex, ey), (vx, vy) = e, v
    r2 = ex * ex + ey * ey
    r = np.sqrt(r2)
    eps = r / bearing.c
    eps_dot = (ex * vx + ey * vy) / (r * bearing.c)
    phi = np.arctan2(ey, ex)
    phi_dot = (ex * vy - ey * vx) / r2
    return eps, eps_dot, phi, phi_dot


def closed_form_force(model, bearing, e, v, omega):
    """The paper's Eqs. 8-9 (Sommerfeld) and 10-11 (Guembel) as in docs/theory.md section 2,
    rotated from the line-of-centres basis e_r = (cos phi, sin phi), e_t = (-sin phi, cos phi)
    to X-Y. Needs e != 0."""
    eps, eps_dot, phi, phi_dot = line_of_centres(bearing, e, v)
    R, L, c, mu = bearing.R, bearing.L, bearing.c, bearing.mu
    s = 1.0 - eps * eps
    spin = omega - 2.0 * phi_dot
    if model == "sommerfeld":
        f_r = -np.pi * mu * R * L**3 * eps_dot * (1.0 + 2.0 * eps**2) / (c**2 * s**2.5)
        f_t = np.pi * mu * R * L**3 * eps * spin / (2.0 * c**2 * s**1.5)
    elif model == "gumbel":
        k = mu * R * L**3 / (2.0 * c**2)
        f_r = -k * (np.pi * eps_dot * (1.0 + 2.0 * eps**2) / s**2.5 + 2.0 * eps**2 * spin / s**2)
        f_t = k * (4.0 * eps * eps_dot / s**2 + np.pi * eps * spin / (2.0 * s**1.5))
    else:
        raise ValueError(f"no closed form for {model!r}")
    cos, sin = np.cos(phi), np.sin(phi)
    return np.array([f_r * cos - f_t * sin, f_r * sin + f_t * cos])


def _full_circle_inverse_h(bearing, e):
    """int_0^2pi dtheta / h."""
    theta, w = _gauss(0.0, TAU)
    h = bearing.c - e[0] * np.cos(theta) - e[1] * np.sin(theta)
    return float(np.sum(w / h))


def friction_torque(model, bearing, e, v, omega):
    """Torque of the film on the journal about its axis [N m], from the wall shear stress
    tau = -mu R omega / h - (h / 2R) dp/dtheta integrated over the journal surface: the
    Couette part over the whole film, the pressure part (by parts: (R/2) int int p dh/dtheta)
    over the model's zone."""
    R, L, mu = bearing.R, bearing.L, bearing.mu
    couette = -mu * R**3 * omega * L * _full_circle_inverse_h(bearing, e)
    start, end = zone(model, bearing, e, v, omega)
    theta, w = _gauss(start, end)
    g, h, cos, sin = _integrand_parts(bearing, e, v, omega, theta)
    dh = e[0] * sin - e[1] * cos
    pressure_dz = -g * L**3 / (12.0 * h**3)  # int p dz
    return couette + 0.5 * R * float(np.sum(w * pressure_dz * dh))


def power_loss(model, bearing, e, v, omega):
    """Viscous dissipation [W]: Couette shear mu R^3 omega^2 L int dtheta/h plus the axial
    Poiseuille flow int int h^3 (dp/dz)^2 / (12 mu) R dtheta dz over the zone, where
    dp/dz = G z / h^3 and int z^2 dz = L^3 / 12."""
    R, L, mu = bearing.R, bearing.L, bearing.mu
    couette = mu * R**3 * omega**2 * L * _full_circle_inverse_h(bearing, e)
    start, end = zone(model, bearing, e, v, omega)
    theta, w = _gauss(start, end)
    g, h, _, _ = _integrand_parts(bearing, e, v, omega, theta)
    return couette + R * L**3 / (144.0 * mu) * float(np.sum(w * g**2 / h**3))
