#!/usr/bin/env python3
"""probes.csv of tests/app/stretch_rotate.prm from the formulas.

Every node follows x -> R(t) (I + e(t) e1 (x) e1) x, so F = R U exactly and
E = (U^2 - I)/2. The objective update sees the rate of deformation at the
step midpoint, D = e' / (1 + e_mid) e1 (x) e1 in the unrotated frame while
stretching and D = 0 while rotating, so the unrotated stress is
diag(lambda + 2 mu, lambda, lambda) S with S = sum over the ramp steps of
(e_{k+1} - e_k) / (1 + (e_k + e_{k+1}) / 2), and sigma = R s R^T. The
velocity is the central-difference one, (u^n - u^{n-1}) / dt.
"""
import math

E, nu = 200e9, 0.3
lam = E * nu / ((1 + nu) * (1 - 2 * nu))
mu = E / (2 * (1 + nu))
w, T, e0 = 3.5e5, 4.487989505e-6, 1e-3
dt, n_steps = 4.487989505e-7, 25
X = (-1.283e-3, -1.283e-3, -1.283e-3)


def strain(t):
    return e0 * min(t / T, 1.0)


def angle(t):
    return w * min(max(t - 1.5 * T, 0.0), T)


def position(t):
    c, s, e = math.cos(angle(t)), math.sin(angle(t)), strain(t)
    x, y, z = X
    return (c * (1 + e) * x - s * z, y, s * (1 + e) * x + c * z)


def fmt(v):
    # The format of PeriDeal's tables: integers plain, others %.12e.
    if v == math.floor(v) and abs(v) < 1e15:
        return str(int(v))
    return "%.12e" % v


print("time,probe,x,y,z,u_x,u_y,u_z,v_x,v_y,v_z,sigma_xx,sigma_yy,sigma_zz,"
      "sigma_xy,sigma_xz,sigma_yz,E_xx,E_yy,E_zz,E_xy,E_xz,E_yz,von_mises,damage")
S = 0.0
for n in range(n_steps + 1):
    t = n * dt
    if n > 0:
        a, b = strain((n - 1) * dt), strain(t)
        S += (b - a) / (1 + 0.5 * (a + b))
    y = position(t)
    u = [y[k] - X[k] for k in range(3)]
    if n == 0:
        v = [0.0, 0.0, 0.0]  # the initial velocity is set below
        y1 = position(dt)
        v = [(y1[k] - y[k]) / dt for k in range(3)]
    else:
        yp = position((n - 1) * dt)
        v = [(y[k] - yp[k]) / dt for k in range(3)]
    th = angle(t)
    c, s = math.cos(th), math.sin(th)
    sx, sy = (lam + 2 * mu) * S, lam * S
    # R = [[c, 0, -s], [0, 1, 0], [s, 0, c]], sigma = R diag(sx, sy, sy) R^T
    sxx = c * c * sx + s * s * sy
    szz = s * s * sx + c * c * sy
    sxz = c * s * (sx - sy)
    vm = abs(sx - sy)
    e = strain(t)
    Exx = 0.5 * ((1 + e) ** 2 - 1)
    row = [t, 0, X[0], X[1], X[2], u[0], u[1], u[2], v[0], v[1], v[2],
           sxx, sy, szz, 0.0, sxz, 0.0, Exx, 0.0, 0.0, 0.0, 0.0, 0.0, vm, 0.0]
    print(",".join(fmt(x) for x in row))
