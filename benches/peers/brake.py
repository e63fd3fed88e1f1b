"""The brake of a `squeal spec` TOML file, assembled the way a brake engineer would in NumPy.

This is the shared module of the NumPy/SciPy peers (benches/peers/*.py). It reads the TOML
that `squeal spec` prints and builds the Galerkin matrices M, K0, K_FF and K_LD of
docs/model.md sections 2-4 by composite Gauss-Legendre quadrature. It is written from the
equations, not from squeal's code, so that agreement between the two is a check of both.

    import brake
    M, K0, Kff, Kld, params = brake.load("brake.toml")            # the spec's own values
    M, K0, Kff, Kld, params = brake.load("brake.toml", mu=1.0)    # a parameter overridden

`params` maps every [[params]] name to the value used. Everything is SI (m, kg, N, s).
"""

import math
import tomllib

import numpy as np

# Composite Gauss-Legendre rule: the integrands are products of sin/cos/sinh/cosh with up to
# about 60 radians of phase over a pad and 10 disc wavelengths over the disc, so a fixed
# 16-point rule on 64 panels integrates them to round-off.
_GL_POINTS = 16
_GL_PANELS = 64


def _rule(a, b, panels=_GL_PANELS, points=_GL_POINTS):
    """Nodes and weights of the composite Gauss-Legendre rule on [a, b]."""
    x, w = np.polynomial.legendre.leggauss(points)
    edges = np.linspace(a, b, panels + 1)
    half = 0.5 * np.diff(edges)
    mid = 0.5 * (edges[1:] + edges[:-1])
    nodes = (mid[:, None] + half[:, None] * x[None, :]).ravel()
    weights = (half[:, None] * w[None, :]).ravel()
    return nodes, weights


def free_free_roots(count):
    """The first `count` roots beta*l of cos(z) cosh(z) = 1 (z > 0), by bisection.

    Written as cos(z) - 1/cosh(z) = 0, which has no overflow; root n lies within 0.02 of
    (n + 1/2) pi.
    """
    roots = []
    for n in range(1, count + 1):
        lo, hi = (n + 0.5) * math.pi - 0.3, (n + 0.5) * math.pi + 0.3
        f = lambda z: math.cos(z) - 1.0 / math.cosh(z)  # noqa: E731
        flo = f(lo)
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            fm = f(mid)
            if (fm < 0) == (flo < 0):
                lo, flo = mid, fm
            else:
                hi = mid
        roots.append(0.5 * (lo + hi))
    return roots


class Disc:
    """Cyclic beam on [-L/2, L/2]: sin(kappa_k x), cos(kappa_k x), k = 1..N/2, amplitude 1."""

    def __init__(self, body, value):
        self.length = float(body["length"])
        self.ei = value(body["ei"])
        self.mass = value(body["mass"])
        self.h = value(body["thickness"])
        self.km = value(body.get("foundation", 0.0))
        self.n = int(body["functions"])

    def phi(self, x, d=0):
        """Rows: functions, columns: points; the d-th x-derivative."""
        x = np.asarray(x, dtype=float)
        out = np.empty((self.n, x.size))
        for k in range(1, self.n // 2 + 1):
            kap = 2.0 * math.pi * k / self.length
            ph = kap * x
            # d-th derivative of sin is sin(. + d pi/2), of cos is cos(. + d pi/2).
            out[2 * k - 2] = kap**d * np.sin(ph + d * math.pi / 2)
            out[2 * k - 1] = kap**d * np.cos(ph + d * math.pi / 2)
        return out


class Pad:
    """Free-free beam on [c - l/2, c + l/2]: 1, 2 xi / l, then the free-free modes."""

    def __init__(self, body, value):
        self.length = float(body["length"])
        self.centre = float(body.get("centre", 0.0))
        self.ei = value(body["ei"])
        self.mass = value(body["mass"])
        self.t = value(body["offset"])
        self.n = int(body["functions"])
        a = self.length / 2.0
        self.betas = [z / self.length for z in free_free_roots(max(self.n - 2, 0))]
        # Normalise each mode to integral y^2 = l and y(+l/2) > 0.
        xs, ws = _rule(-a, a)
        self.scale = []
        for m in range(len(self.betas)):
            y = self._raw(m, xs, 0)
            s = math.sqrt(self.length / float(np.dot(ws, y * y)))
            end = self._raw(m, np.array([a]), 0)[0]
            self.scale.append(s if end > 0 else -s)

    def _raw(self, m, xi, d):
        """Unnormalised mode m (0-based) and its d-th derivative at local xi.

        Symmetric modes (m even): cos(b xi) + cos(b a) cosh(b xi)/cosh(b a);
        antisymmetric (m odd): sin(b xi) + sin(b a) sinh(b xi)/sinh(b a). The hyperbolic ratios
        are written with exponentials of non-positive arguments, so they never overflow.
        """
        b = self.betas[m]
        a = self.length / 2.0
        e1 = np.exp(b * (xi - a))  # e^{b(xi - a)} <= 1
        e2 = np.exp(-b * (xi + a))  # e^{-b(xi + a)} <= 1
        e0 = math.exp(-2.0 * b * a)
        bd = b**d
        trig = bd * (np.cos(b * xi + d * math.pi / 2) if m % 2 == 0 else np.sin(b * xi + d * math.pi / 2))
        sgn = (-1.0) ** d  # derivative of e^{-b(xi + a)} brings -b each time
        if m % 2 == 0:
            # cosh(b xi)/cosh(b a) and its derivatives.
            hyp = bd * (e1 + sgn * e2) / (1.0 + e0)
            return trig + math.cos(b * a) * hyp
        hyp = bd * (e1 - sgn * e2) / (1.0 - e0)
        return trig + math.sin(b * a) * hyp

    def phi(self, x, d=0):
        """Rows: functions, columns: points (global x); the d-th x-derivative."""
        xi = np.asarray(x, dtype=float) - self.centre
        out = np.empty((self.n, xi.size))
        out[0] = 1.0 if d == 0 else 0.0
        if self.n > 1:
            out[1] = (2.0 * xi / self.length) if d == 0 else (2.0 / self.length if d == 1 else 0.0)
        for m in range(self.n - 2):
            out[m + 2] = self.scale[m] * self._raw(m, xi, d)
        return out


class Rigid:
    """Rigid body: translation 1, and pitch 2 (x - c)/Lp when [bodies.pitch] is given."""

    def __init__(self, body, value):
        self.mass = value(body["mass"])
        self.centre = float(body.get("centre", 0.0))
        pitch = body.get("pitch")
        self.lp = float(pitch["length"]) if pitch else None
        if pitch and "inertia" in pitch:
            self.inertia = value(pitch["inertia"])
        elif pitch:
            self.inertia = self.mass * self.lp**2 / 12.0
        self.n = 2 if pitch else 1

    def phi(self, x, d=0):
        """Rows: functions, columns: points."""
        x = np.asarray(x, dtype=float)
        out = np.zeros((self.n, x.size))
        if d == 0:
            out[0] = 1.0
        if self.n == 2:
            out[1] = 2.0 * (x - self.centre) / self.lp if d == 0 else (2.0 / self.lp if d == 1 else 0.0)
        return out


def _integral(fa, da, fb, db, a, b):
    """integral_a^b phi_i^(da) phi_j^(db) dx for every pair (i of body fa, j of body fb)."""
    xs, ws = _rule(a, b)
    return (fa.phi(xs, da) * ws) @ fb.phi(xs, db).T


def read(path):
    """The spec as a dict (the TOML that `squeal spec` prints)."""
    with open(path, "rb") as f:
        return tomllib.load(f)


def assemble(spec, **overrides):
    """(M, K0, Kff, Kld, params) of a spec dict, with [[params]] values overridden by name."""
    params = {p["name"]: float(p["value"]) for p in spec.get("params", [])}
    for k, v in overrides.items():
        if k not in params:
            raise KeyError(f"no parameter named {k!r} (have {sorted(params)})")
        params[k] = float(v)

    def value(v):
        return params[v] if isinstance(v, str) else float(v)

    kinds = {"disc": Disc, "pad": Pad, "rigid": Rigid}
    bodies, offset, index = [], [], {}
    n = 0
    for b in spec["bodies"]:
        body = kinds[b["kind"]](b, value)
        index[b["name"]] = len(bodies)
        bodies.append(body)
        offset.append(n)
        n += body.n
    M, K0, Kff, Kld = (np.zeros((n, n)) for _ in range(4))

    def block(A, i, j):
        return A[offset[i] : offset[i] + bodies[i].n, offset[j] : offset[j] + bodies[j].n]

    # Bodies: mass and bending (and the disc's foundation).
    for i, body in enumerate(bodies):
        if isinstance(body, Disc):
            a, b = -body.length / 2, body.length / 2
            block(M, i, i)[:] += body.mass * _integral(body, 0, body, 0, a, b)
            block(K0, i, i)[:] += body.ei * _integral(body, 2, body, 2, a, b)
            block(K0, i, i)[:] += body.km * _integral(body, 0, body, 0, a, b)
        elif isinstance(body, Pad):
            a, b = body.centre - body.length / 2, body.centre + body.length / 2
            block(M, i, i)[:] += body.mass * _integral(body, 0, body, 0, a, b)
            block(K0, i, i)[:] += body.ei * _integral(body, 2, body, 2, a, b)
        else:
            block(M, i, i)[0, 0] += body.mass
            if body.n == 2:
                block(M, i, i)[1, 1] += 4.0 * body.inertia / body.lp**2

    # Linings (docs/model.md section 4): normal springs k_l, friction moments, follower forces.
    for lin in spec.get("linings", []):
        d = index[lin["disc"]]
        disc = bodies[d]
        kl, mu, n0 = value(lin["stiffness"]), value(lin["friction"]), value(lin["preload"])
        sign = 1.0 if lin.get("rotation", "forward") == "forward" else -1.0
        consistent = lin.get("form", "paper") == "consistent"
        ld = lin.get("lining_deformation", True)
        ff = lin.get("follower_force", True)
        if lin["pad"] == "ground":
            p, (a, b) = None, lin["span"]
        else:
            p = index[lin["pad"]]
            pad = bodies[p]
            a, b = pad.centre - pad.length / 2, pad.centre + pad.length / 2

        def I(f, g):  # noqa: E743
            return _integral(f, 0, g, 0, a, b)

        def F(f, g):
            return _integral(f, 0, g, 1, a, b)

        def J(f, g):
            # Paper form: integral phi_a phi_b'; consistent: -integral phi_a' phi_b.
            return -_integral(f, 1, g, 0, a, b) if consistent else F(f, g)

        block(K0, d, d)[:] += kl * I(disc, disc)
        if ld:
            block(Kld, d, d)[:] += sign * mu * kl * disc.h / 2 * J(disc, disc)
        if ff:
            block(Kff, d, d)[:] += sign * mu * n0 * F(disc, disc)
        if p is not None:
            block(K0, d, p)[:] -= kl * I(disc, pad)
            block(K0, p, d)[:] -= kl * I(pad, disc)
            block(K0, p, p)[:] += kl * I(pad, pad)
            if ld:
                block(Kld, d, p)[:] -= sign * mu * kl * disc.h / 2 * J(disc, pad)
                block(Kld, p, d)[:] += sign * mu * kl * pad.t * J(pad, disc)
                block(Kld, p, p)[:] -= sign * mu * kl * pad.t * J(pad, pad)
            if ff:
                block(Kff, p, d)[:] -= sign * mu * n0 * F(pad, disc)

    # Point springs: k g g^T, g = +phi_a(x_a) on a, -phi_b(x_b) on b (ground: nothing).
    for s in spec.get("springs", []):
        at = s["at"]
        at_b = s.get("at_b", at)
        ks = s["stiffness"]
        for q, (xa, xb) in enumerate(zip(at, at_b)):
            k = value(ks[0] if len(ks) == 1 else ks[q])
            g = np.zeros(n)
            for name, x, sg in ((s["a"], xa, 1.0), (s["b"], xb, -1.0)):
                if name == "ground":
                    continue
                i = index[name]
                g[offset[i] : offset[i] + bodies[i].n] += sg * bodies[i].phi([x])[:, 0]
            K0 += k * np.outer(g, g)

    return M, K0, Kff, Kld, params


def load(toml_path, **overrides):
    """(M, K0, Kff, Kld, params) of the spec file at toml_path (see `assemble`)."""
    return assemble(read(toml_path), **overrides)


def layout(spec):
    """(offset, count) of the disc's functions in the dof vector, for nodal diameters."""
    n = 0
    for b in spec["bodies"]:
        count = {"disc": lambda: int(b["functions"]), "pad": lambda: int(b["functions"]),
                 "rigid": lambda: 2 if b.get("pitch") else 1}[b["kind"]]()
        if b["kind"] == "disc":
            return n, count
        n += count
    raise ValueError("the spec has no disc")


def s_of_nu(nu):
    """s = i sqrt(nu), principal root (Im s >= 0); a real negative nu gives +sqrt(-nu)."""
    nu = np.asarray(nu, dtype=complex)
    s = 1j * np.sqrt(nu)
    neg = (nu.imag == 0) & (nu.real < 0)
    s[neg] = np.sqrt(-nu.real[neg])
    return s


def unstable(s):
    """The squeal test of docs/model.md section 5: Re s > 1e-3 1/s and > 1e-7 |s|."""
    return (s.real > 1e-3) & (s.real > 1e-7 * np.abs(s))


def standard_form(M, K):
    """M^-1/2 K M^-1/2 for a diagonal M (the basis makes it so), and the scaling vector."""
    d = np.diag(M)
    off = M - np.diag(d)
    if np.abs(off).max() > 1e-12 * d.max():
        raise ValueError("M is not diagonal: use the generalized solve")
    r = 1.0 / np.sqrt(d)
    return r[:, None] * K * r[None, :], r
