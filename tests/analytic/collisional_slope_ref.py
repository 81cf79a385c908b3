"""The collisional gaits on a slope (docs/collisional.md, "On a slope", S1-S22), evaluated independently.

Pure Python (no numpy), in the style of tests/analytic/collisional_ref.py, from which the level-ground numbers
are imported for comparison. Ground at angle G (radians, positive uphill); x along the slope in the
direction of travel, y along the ground normal; gravity g = (-sin G, -cos G). Units m = g = l_max = 1.
Run it: `python3 tests/analytic/collisional_slope_ref.py` prints the self-checks and the tables and exits 1 on
any failure (about three minutes; `--quick` does the S21 table at one point only).
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import collisional_ref as ref  # noqa: E402


def segment_time(c, alpha, beta, panels=200):
    """int_alpha^beta dpsi / sqrt(c + 4 sin^2(psi/2)) for 0 <= alpha < beta (S6).

    c > 0: sin(psi/2) = (sqrt(c)/2) sinh s; c < 0: sin(psi/2) = (sqrt(-c)/2) cosh s. Either way the
    integrand becomes 1/cos(psi/2), smooth; Simpson's rule in s, as tests/analytic/collisional_ref.py does.
    """
    if beta <= alpha:
        return 0.0
    if c > 0:
        r = math.sqrt(c)
        s_of = lambda psi: math.asinh(2 * math.sin(psi / 2) / r)
        f = lambda s: 1.0 / math.sqrt(max(1.0 - (0.5 * r * math.sinh(s)) ** 2, 1e-300))
    else:
        r = math.sqrt(max(-c, 1e-300))
        s_of = lambda psi: math.acosh(max(2 * math.sin(psi / 2) / r, 1.0))
        f = lambda s: 1.0 / math.sqrt(max(1.0 - (0.5 * r * math.cosh(s)) ** 2, 1e-300))
    lo, hi = s_of(alpha), s_of(beta)
    h = (hi - lo) / panels
    total = f(lo) + f(hi)
    for i in range(1, panels):
        total += (4 if i % 2 else 2) * f(lo + i * h)
    return total * h / 3


def arc(m, phi, slope):
    """The stance arc theta in [-phi, phi] of a unit rigid leg under tilted gravity (S4-S6).

    m = the least speed squared on the arc (at psi = 0 if the arc passes the true vertical, else at
    the end nearer to it). Returns (arc time, v0^2 at heel strike, v1^2 before push-off, c = a - 2).
    """
    psi0, psi1 = -phi - slope, phi - slope  # angles from the true vertical, psi = theta - G
    if psi0 <= 0 <= psi1:  # the arc passes its top: S6a
        c = m
        time = segment_time(c, 0.0, -psi0) + segment_time(c, 0.0, psi1)
    else:  # the whole arc on one side of the vertical: S6b
        near, far = sorted((abs(psi0), abs(psi1)))
        c = m - 4 * math.sin(near / 2) ** 2
        time = segment_time(c, near, far)
    return time, c + 4 * math.sin(psi0 / 2) ** 2, c + 4 * math.sin(psi1 / 2) ** 2, c


def walking(speed, step, slope):
    """Inverted-pendulum walking on a slope (S3-S10): works, speeds, impulses, feasibility."""
    phi = math.asin(step / 2)
    period = step / speed
    # The arc time falls as the least speed grows (S7): T(m) = D/V by bisection in log m.
    excess = lambda x: period - arc(math.exp(x), phi, slope)[0]
    # If the arc passes its top, T -> infinity as m -> 0 and there is always a root; if not, T(0)
    # is finite and slower walks do not exist (S7).
    reachable = excess(-30.0) <= 0
    log_m = ref.bisect(excess, -30.0, 5.0, 56)
    time, v0sq, v1sq, c = arc(math.exp(log_m), phi, slope)
    v0, v1 = math.sqrt(v0sq), math.sqrt(v1sq)
    s2, c2 = step * math.sqrt(1 - step ** 2 / 4), 1 - step ** 2 / 2  # sin 2 phi, cos 2 phi
    pushoff = (v0 - v1 * c2) / s2  # S8
    heelstrike = (v1 - v0 * c2) / s2
    w_pos, w_neg = pushoff ** 2 / 2, -heelstrike ** 2 / 2  # S9
    force0, force1 = math.cos(phi + slope) - v0sq, math.cos(phi - slope) - v1sq  # S5
    checks = {"arc": reachable, "pushoff": pushoff >= 0, "heelstrike": heelstrike >= 0,
              "compressive": min(force0, force1) >= 0}
    return {"cost": w_pos / step, "w_pos": w_pos, "w_neg": w_neg, "v0": v0, "v1": v1, "angle": phi,
            "pushoff": pushoff, "heelstrike": heelstrike, "arc_time": time, "top_speed_sq": c,
            "force_min": min(force0, force1), "checks": checks, "feasible": all(checks.values())}


def walking_leg(speed, step, slope, leg):
    """Walking on a rigid leg of constant length leg <= 1 (S19): the unit-leg walk at (V/sqrt l, D/l)."""
    w = walking(speed / math.sqrt(leg), step / leg, slope)
    return dict(w, cost=w["cost"], w_pos=w["w_pos"] * leg, w_neg=w["w_neg"] * leg)


def running(speed, step, slope):
    """Impulsive running on a slope (S12-S15): works of the bounce and the cost."""
    period = step / speed
    w_in = speed * math.sin(slope) - period / 2  # velocity along the leg n = -g before the bounce
    w_out = speed * math.sin(slope) + period / 2  # and after
    w_pos = (max(0.0, w_out) ** 2 - max(0.0, w_in) ** 2) / 2
    w_neg = -(max(0.0, -w_in) ** 2 - max(0.0, -w_out) ** 2) / 2
    return {"cost": w_pos / step, "w_pos": w_pos, "w_neg": w_neg, "impulse": period,
            "takeoff_velocity": (speed + math.sin(slope) * period / 2, math.cos(slope) * period / 2)}


def arc_range(u0, psi_s, psi_e, panels=200):
    """Time on a unit rigid arc from psi_s to psi_e > psi_s (angles from the true vertical) entered
    at speed u0 (S6 with an arbitrary range), and the exit speed squared; None if it stalls."""
    c = u0 * u0 - 4 * math.sin(psi_s / 2) ** 2
    exit_sq = c + 4 * math.sin(psi_e / 2) ** 2
    if psi_e <= psi_s:
        return 0.0, u0 * u0
    if psi_s <= 0 <= psi_e:
        if c <= 0:
            return None
        return segment_time(c, 0.0, -psi_s, panels) + segment_time(c, 0.0, psi_e, panels), exit_sq
    if exit_sq <= 0:
        return None
    near, far = sorted((abs(psi_s), abs(psi_e)))
    return segment_time(c, near, far, panels), exit_sq


def pendular_member(speed, step, slope, alpha, beta, flight):
    """The residuals and works of the pendular-running member (alpha, beta, t_f) of S16."""
    gx, gy = -math.sin(slope), -math.cos(slope)
    dx, dy = step - math.sin(alpha) - math.sin(beta), math.cos(alpha) - math.cos(beta)
    ox, oy = dx / flight - gx * flight / 2, dy / flight - gy * flight / 2  # take-off velocity
    lx, ly = dx / flight + gx * flight / 2, dy / flight + gy * flight / 2  # landing velocity
    u1 = ox * math.cos(beta) - oy * math.sin(beta)  # tangential part at push-off
    impulse = ox * math.sin(beta) + oy * math.cos(beta)  # radial part: the push-off
    u0 = lx * math.cos(alpha) + ly * math.sin(alpha)  # tangential part kept by the heel strike
    heel = -(lx * -math.sin(alpha) + ly * math.cos(alpha))  # the approaching part removed
    energy = u1 * u1 - u0 * u0 - 2 * (math.cos(alpha + slope) - math.cos(beta - slope))  # S3
    arc_t = arc_range(u0, -alpha - slope, beta - slope) if u0 > 0 else None
    period = (arc_t[0] + flight - step / speed) if arc_t else None
    return {"energy": energy, "period": period, "u0": u0, "u1": u1, "pushoff": impulse,
            "heelstrike": heel, "w_pos": impulse ** 2 / 2, "w_neg": -heel ** 2 / 2,
            "cost": impulse ** 2 / (2 * step), "alpha": alpha, "beta": beta, "flight": flight,
            "arc_time": arc_t[0] if arc_t else None,
            "force_min": min(math.cos(alpha + slope) - u0 * u0, math.cos(beta - slope) - u1 * u1)}


def pendular_solve(speed, step, slope, flight, guess):
    """(alpha, beta) for a given flight time by Newton on the energy and period residuals (S16)."""
    alpha, beta = guess
    for _ in range(60):
        m = pendular_member(speed, step, slope, alpha, beta, flight)
        if m["period"] is None:
            return None
        r = (m["energy"], m["period"])
        if abs(r[0]) < 1e-14 and abs(r[1]) < 1e-13 * max(1.0, step / speed):  # rounding grows with D/V
            break
        h = 1e-7
        ma = pendular_member(speed, step, slope, alpha + h, beta, flight)
        mb = pendular_member(speed, step, slope, alpha, beta + h, flight)
        if ma["period"] is None or mb["period"] is None:
            return None
        a11, a21 = (ma["energy"] - r[0]) / h, (ma["period"] - r[1]) / h
        a12, a22 = (mb["energy"] - r[0]) / h, (mb["period"] - r[1]) / h
        det = a11 * a22 - a12 * a21
        if det == 0:
            return None
        da, db = (-r[0] * a22 + r[1] * a12) / det, (-a11 * r[1] + a21 * r[0]) / det
        lam = 1.0
        while lam > 1e-6 and pendular_member(speed, step, slope, alpha + lam * da, beta + lam * db,
                                             flight)["period"] is None:
            lam /= 2
        alpha, beta = alpha + lam * da, beta + lam * db
    else:
        return None
    m = pendular_member(speed, step, slope, alpha, beta, flight)
    m["feasible"] = (m["pushoff"] >= 0 and m["heelstrike"] >= 0 and m["u1"] > 0 and
                     m["force_min"] >= 0 and beta >= -alpha)
    return m


def pendular_family(speed, step, slope, samples=24):
    """The family from the bounce (alpha = -G, beta = G, t_f = D/V) towards the walk (t_f -> 0), by
    continuation in the flight time (alpha alone is not monotone along it on a slope: the heel-strike
    angle can pass asin(D/2)); stops where the Newton solve fails."""
    members, guess = [], (-slope, slope)
    for i in range(samples):  # t_f = (D/V)(1 - i/N)^2: small steps towards the walk
        flight = step / speed * (1 - i / samples) ** 2
        m = pendular_solve(speed, step, slope, flight, guess)
        if m is None:
            break
        members.append(m)
        guess = (m["alpha"], m["beta"])
    return members


def optimal_pendular(speed, step, slope, samples=48, iterations=40):
    """The cheapest feasible member of S16 (a scan in t_f along the family, then golden section), with the
    two ends (the bounce S15 and the walk S9) as candidates."""
    fam = [m for m in pendular_family(speed, step, slope, samples)]
    cands = [(running(speed, step, slope)["cost"], "impulsive_running", None)]
    w = walking(speed, step, slope)
    if w["feasible"]:
        cands.append((w["cost"], "walking", None))
    feas = [i for i, m in enumerate(fam) if m["feasible"]]
    if feas:
        i = min(feas, key=lambda k: fam[k]["cost"])
        a, b = fam[max(i - 1, 0)]["flight"], fam[min(i + 1, len(fam) - 1)]["flight"]
        guess = (fam[i]["alpha"], fam[i]["beta"])
        def cost(flight):
            m = pendular_solve(speed, step, slope, flight, guess)
            return (m["cost"] if m and m["feasible"] else math.inf), m
        g = (math.sqrt(5) - 1) / 2
        c, d = b - g * (b - a), a + g * (b - a)
        (fc, mc), (fd, md) = cost(c), cost(d)
        for _ in range(iterations):
            if fc < fd:
                b, d, fd, md = d, c, fc, mc
                c = b - g * (b - a)
                fc, mc = cost(c)
            else:
                a, c, fc, mc = c, d, fd, md
                d = a + g * (b - a)
                fd, md = cost(d)
        best = min((fam[i]["cost"], fam[i]), (fc, mc), (fd, md), key=lambda t: t[0])
        cands.append((best[0], "pendular_running", best[1]))
    return min(cands, key=lambda t: t[0])


def simulate_pendular(step, slope, m, h=2e-3):
    """RK4 through one member of S16: the arc from theta = -alpha at speed u0 to theta = beta, the
    push-off, the flight for t_f, the heel strike; returns the landing point, velocity and works."""
    gx, gy = -math.sin(slope), -math.cos(slope)
    theta = -m["alpha"]
    state = [theta, m["u0"]]
    f = lambda y: [y[1], math.sin(y[0] - slope)]  # theta'' = sin(psi), S3
    t = 0.0
    if m["beta"] > theta:
        while True:
            nxt = rk4(f, state, h)
            if nxt[0] >= m["beta"]:
                lo, hi = 0.0, h
                for _ in range(60):
                    mid = 0.5 * (lo + hi)
                    if rk4(f, state, mid)[0] >= m["beta"]:
                        hi = mid
                    else:
                        lo = mid
                state, t = rk4(f, state, 0.5 * (lo + hi)), t + 0.5 * (lo + hi)
                break
            state, t = nxt, t + h
    b, om = m["beta"], state[1]
    vx, vy = om * math.cos(b), -om * math.sin(b)
    ke0 = (vx * vx + vy * vy) / 2
    vx, vy = vx + m["pushoff"] * math.sin(b), vy + m["pushoff"] * math.cos(b)
    w_pos = (vx * vx + vy * vy) / 2 - ke0
    fl = [math.sin(b), math.cos(b), vx, vy]
    n = max(1, int(math.ceil(m["flight"] / h)))
    for _ in range(n):
        fl = rk4(lambda y: [y[2], y[3], gx, gy], fl, m["flight"] / n)
    a = m["alpha"]
    en = (-math.sin(a), math.cos(a))
    ke1 = (fl[2] ** 2 + fl[3] ** 2) / 2
    approach = fl[2] * en[0] + fl[3] * en[1]
    vx, vy = fl[2] - approach * en[0], fl[3] - approach * en[1]
    return {"arc_time": t, "landing": (fl[0], fl[1]), "target": (step - math.sin(a), math.cos(a)),
            "u_out": math.hypot(vx, vy), "w_pos": w_pos, "w_neg": (vx * vx + vy * vy) / 2 - ke1,
            "tangential": vx * math.cos(a) + vy * math.sin(a)}


def passive_walking(step, slope):
    """The walk with no push-off on a downhill slope (S17-S18): exists?, speed, speeds at the ends."""
    if slope >= 0:
        return {"exists": False, "speed": None}
    phi = math.asin(step / 2)
    s2, c2 = step * math.sqrt(1 - step ** 2 / 4), 1 - step ** 2 / 2
    v1sq = -2 * step * math.sin(slope) / s2 ** 2
    v0sq = v1sq * c2 ** 2
    psi0, psi1 = -phi - slope, phi - slope
    if psi0 <= 0:  # passes the top: c = v_top^2 must be positive
        c = v0sq - 4 * math.sin(psi0 / 2) ** 2
        top_ok = c > 0
    else:  # falls the whole arc: the least speed, v0, is positive
        c = v0sq - 4 * math.sin(psi0 / 2) ** 2
        top_ok = v0sq > 0
    force_ok = math.cos(phi + slope) - v0sq >= 0 and math.cos(phi - slope) - v1sq >= 0
    exists = top_ok and force_ok and c2 > 0
    if not top_ok:
        return {"exists": False, "speed": None, "v0": math.sqrt(v0sq), "v1": math.sqrt(v1sq)}
    m = c if psi0 <= 0 else v0sq
    time = arc(m, phi, slope)[0]
    return {"exists": exists, "speed": step / time, "arc_time": time, "v0": math.sqrt(v0sq),
            "v1": math.sqrt(v1sq), "w_neg": step * math.sin(slope), "force_ok": force_ok}


def passive_speed_leg(step, slope, leg):
    """V_passive(D, G; l) = sqrt(l) V_passive(D/l, G) (S19), or None where it does not exist."""
    p = passive_walking(step / leg, slope)
    return math.sqrt(leg) * p["speed"] if p.get("exists") else None


def passive_leg(speed, step, slope):
    """A constant leg length l <= 1 whose walk at (V, D, G) has no push-off (S19), or None.

    V_passive(D, G; l) falls with l: scan l down from 1 for a bracket, then bisect."""
    top = passive_speed_leg(step, slope, 1.0)
    if top is None or speed > top:
        return None
    hi = 1.0
    for i in range(1, 200):
        lo = 1.0 - 0.005 * i
        if lo <= step / 2:
            return None
        v = passive_speed_leg(step, slope, lo)
        if v is None:
            return None
        if v <= speed:
            return ref.bisect(lambda l: (passive_speed_leg(step, slope, l) or 0.0) - speed, lo, hi, 60)
        hi = lo
    return None


def passive_step_range(slope):
    """The band of D with a passive walk at slope G < 0 (S18), by a scan and bisection of its ends."""
    grid = [1e-5 * (1.4142 / 1e-5) ** (i / 2000) for i in range(2001)]
    ok = [passive_walking(d, slope)["exists"] if passive_walking(d, slope).get("speed") else False for d in grid]
    idx = [i for i, e in enumerate(ok) if e]
    if not idx:
        return None
    exists = lambda d: bool(passive_walking(d, slope).get("exists"))
    i0, i1 = idx[0], idx[-1]
    lo = grid[i0] if i0 == 0 else ref.bisect(lambda d: 1.0 if exists(d) else -1.0, grid[i0 - 1], grid[i0], 50)
    hi = grid[i1] if i1 == len(grid) - 1 else ref.bisect(lambda d: -1.0 if exists(d) else 1.0, grid[i1], grid[i1 + 1], 50)
    return lo, hi


def weighted_cost(cost, slope, weights):
    """C_w from C (S2c): (B1 + B2) C - B2 sin G, valid for any periodic gait on the slope."""
    b1, b2 = weights
    return (b1 + b2) * cost - b2 * math.sin(slope)


# ---- brute force: integrate the same collisional gaits and apply the impulses -------------------


def rk4(f, y, h):
    k1 = f(y)
    k2 = f([a + h / 2 * b for a, b in zip(y, k1)])
    k3 = f([a + h / 2 * b for a, b in zip(y, k2)])
    k4 = f([a + h * b for a, b in zip(y, k3)])
    return [a + h / 6 * (p + 2 * q + 2 * r + s) for a, p, q, r, s in zip(y, k1, k2, k3, k4)]


def simulate_walk(step, slope, v0, pushoff, h=2e-3):
    """Integrate the arc (x, y, vx, vy on a rigid leg: leg force from the constraint) from
    theta = -phi with speed v0 to theta = +phi, apply the push-off impulse along the old leg and a
    plastic heel strike on the new one. Returns arc time, works, returned velocity, least leg force."""
    phi = math.asin(step / 2)
    gx, gy = -math.sin(slope), -math.cos(slope)

    def f(s):  # Cartesian motion about the foot at the origin, leg force F = v^2 - g.r (|r| = 1)
        x, y, vx, vy = s
        force = (vx * vx + vy * vy) + (gx * x + gy * y)
        r = math.hypot(x, y)
        return [vx, vy, gx - force * x / r, gy - force * y / r]

    def leg_force(s):  # compression F = -g.r - v^2 (radial balance)
        return -(gx * s[0] + gy * s[1]) - (s[2] ** 2 + s[3] ** 2)

    state = [-math.sin(phi), math.cos(phi), v0 * math.cos(phi), v0 * math.sin(phi)]
    t, fmin = 0.0, leg_force(state)
    while True:
        nxt = rk4(f, state, h)
        if math.atan2(nxt[0], nxt[1]) >= phi:
            lo, hi = 0.0, h  # the step that lands exactly on theta = phi
            for _ in range(60):
                mid = 0.5 * (lo + hi)
                if math.atan2(*rk4(f, state, mid)[:2]) >= phi:
                    hi = mid
                else:
                    lo = mid
            state, t = rk4(f, state, 0.5 * (lo + hi)), t + 0.5 * (lo + hi)
            break
        state, t = nxt, t + h
        fmin = min(fmin, leg_force(state))
    fmin = min(fmin, leg_force(state))
    vx, vy = state[2], state[3]
    ke_end = (vx * vx + vy * vy) / 2
    vx, vy = vx + pushoff * math.sin(phi), vy + pushoff * math.cos(phi)  # along the old leg
    ke_mid = (vx * vx + vy * vy) / 2
    n_new = (-math.sin(phi), math.cos(phi))  # new foot at (D, 0): new leg points foot -> mass
    approach = vx * n_new[0] + vy * n_new[1]
    heel = -min(approach, 0.0)  # plastic: remove the approaching component only
    vx, vy = vx + heel * n_new[0], vy + heel * n_new[1]
    ke_out = (vx * vx + vy * vy) / 2
    return {"arc_time": t, "w_pos": ke_mid - ke_end, "w_neg": ke_out - ke_mid, "v_out": (vx, vy),
            "heel": heel, "force_min": fmin, "v1": math.sqrt(2 * ke_end),
            "gravity_work": ke_end - v0 * v0 / 2}


def simulate_run(speed, step, slope, pieces=200000, h=1e-2):
    """Fly from a bounce with the formula's take-off velocity for D/V (RK4), then re-apply the bounce
    impulse in small pieces along n = -g, summing the positive and the negative work."""
    gx, gy = -math.sin(slope), -math.cos(slope)
    u = list(running(speed, step, slope)["takeoff_velocity"])
    period = step / speed
    f = lambda s: [s[2], s[3], gx, gy]
    state, n = [0.0, 0.0, u[0], u[1]], int(math.ceil(period / h))
    for _ in range(n):
        state = rk4(f, state, period / n)
    vx, vy = state[2], state[3]
    jx, jy = u[0] - vx, u[1] - vy  # the impulse the bounce needs
    impulse = math.hypot(jx, jy)
    along = (jx * -gx + jy * -gy) / impulse  # cosine to the true vertical
    w_pos = w_neg = 0.0
    for _ in range(pieces):
        ke = (vx * vx + vy * vy) / 2
        vx, vy = vx + jx / pieces, vy + jy / pieces
        d = (vx * vx + vy * vy) / 2 - ke
        if d > 0:
            w_pos += d
        else:
            w_neg += d
    return {"landing": (state[0], state[1]), "impulse": impulse, "along_vertical": along,
            "w_pos": w_pos, "w_neg": w_neg, "v_out": (vx, vy), "v_takeoff": tuple(u)}


# ---- self-check --------------------------------------------------------------------------------


def main():
    failures = []

    def check(name, value, target, tol):
        err = abs(value - target) / max(1.0, abs(target))
        if not err <= tol:
            failures.append(f"{name}: {value!r} vs {target!r} (err {err:.2e} > {tol:g})")

    # (a) G = 0 is today's problem.
    for v, d in [(0.3, 0.5), (0.5, 0.5), (0.7, 1.0), (1.0, 0.5), (0.4, 0.8), (1.0, 1.0), (1.2, 1.4)]:
        w, w_ref = walking(v, d, 0.0), ref.walking(v, d)
        check(f"walk G=0 cost ({v},{d})", w["cost"], w_ref["cost"], 1e-12)
        check(f"walk G=0 V_I ({v},{d})", w["v0"], w_ref["pushoff_speed"], 1e-12)
        check(f"walk G=0 v1 ({v},{d})", w["v1"], w_ref["pushoff_speed"], 1e-12)
        check(f"walk G=0 W- ({v},{d})", -w["w_neg"] / d, w_ref["cost"], 1e-12)
        if w["feasible"] != w_ref["feasible"]:
            failures.append(f"walk G=0 feasibility ({v},{d})")
        check(f"run G=0 ({v},{d})", running(v, d, 0.0)["cost"], ref.impulsive_running(v, d), 1e-12)
        check(f"run G=0 W- ({v},{d})", -running(v, d, 0.0)["w_neg"] / d, ref.impulsive_running(v, d), 1e-12)
    print("(a) G = 0 against tests/analytic/collisional_ref.py: done")

    # (b) W+ + W- = D sin G (S1) and (c) against brute-force simulation.
    points = [(v, d, g) for v in (0.3, 0.5, 1.0) for d in (0.5, 1.0) for g in (-0.2, -0.05, 0.05, 0.2)]
    points += [(0.45, 0.65, -0.1), (0.4, 0.3, 0.3), (0.6, 0.3, -0.3), (0.8, 1.2, 0.1)]
    points += [(0.2, 0.3, 0.3), (0.2, 0.3, -0.3)]  # S6b with c < 0: the arc never reaches psi = 0
    worst = {"identity": 0.0, "walk_sim": 0.0, "run_sim": 0.0}
    for v, d, g in points:
        w = walking(v, d, g)
        check(f"walk identity ({v},{d},{g})", w["w_pos"] + w["w_neg"], d * math.sin(g), 1e-12)
        worst["identity"] = max(worst["identity"], abs(w["w_pos"] + w["w_neg"] - d * math.sin(g)))
        r = running(v, d, g)
        check(f"run identity ({v},{d},{g})", r["w_pos"] + r["w_neg"], d * math.sin(g), 1e-12)
        if w["checks"]["arc"]:
            s = simulate_walk(d, g, w["v0"], max(w["pushoff"], 0.0))
            phi = w["angle"]
            out = math.hypot(*s["v_out"])
            tangent = (s["v_out"][0] * -math.sin(phi) + s["v_out"][1] * math.cos(phi))
            errs = [abs(s["arc_time"] - d / v) / (d / v), abs(s["v1"] - w["v1"]),
                    abs(s["force_min"] - w["force_min"]), abs(s["gravity_work"] + d * math.sin(g))]
            if w["pushoff"] >= 0 and w["heelstrike"] >= 0:
                errs += [abs(out - w["v0"]), abs(tangent), abs(s["w_pos"] - w["w_pos"]),
                         abs(s["w_neg"] - w["w_neg"]), abs(s["heel"] - w["heelstrike"])]
            for i, e in enumerate(errs):
                if not e <= 1e-8:
                    failures.append(f"walk sim ({v},{d},{g}) quantity {i}: err {e:.2e}")
            worst["walk_sim"] = max(worst["walk_sim"], max(errs))
        s = simulate_run(v, d, g)
        errs = [abs(s["landing"][0] - d), abs(s["landing"][1]), abs(s["impulse"] - r["impulse"]),
                abs(s["along_vertical"] - 1), abs(s["w_pos"] - r["w_pos"]), abs(s["w_neg"] - r["w_neg"]),
                abs(s["v_out"][0] - s["v_takeoff"][0]) + abs(s["v_out"][1] - s["v_takeoff"][1])]
        for i, e in enumerate(errs):
            if not e <= 1e-8:
                failures.append(f"run sim ({v},{d},{g}) quantity {i}: err {e:.2e}")
        worst["run_sim"] = max(worst["run_sim"], max(errs))
    # The passive walk: no push-off, and its speed gives back P = 0 through the walking solver.
    for d, g in [(0.5, -0.05), (0.65, -0.1), (0.4, -0.009), (1.0, -0.2), (0.3, -0.3)]:
        p = passive_walking(d, g)
        if p["speed"] is None:
            continue
        w = walking(p["speed"], d, g)
        check(f"passive P=0 ({d},{g})", w["pushoff"], 0.0, 1e-9)
        check(f"passive W- ({d},{g})", w["w_neg"], d * math.sin(g), 1e-9)
        s = simulate_walk(d, g, p["v0"], 0.0)
        check(f"passive sim period ({d},{g})", s["arc_time"], p["arc_time"], 1e-8)
        check(f"passive sim returns ({d},{g})", math.hypot(*s["v_out"]), p["v0"], 1e-8)
        check(f"passive sim W+ ({d},{g})", s["w_pos"], 0.0, 1e-12)
    # The weights identity (S2c) on both branches.
    for v, d, g in points:
        for gait in (walking(v, d, g), running(v, d, g)):
            b1, b2 = 4.0, 1 / 1.2
            direct = (b1 * gait["w_pos"] + b2 * abs(gait["w_neg"])) / d
            check(f"weights ({v},{d},{g})", weighted_cost(gait["cost"], g, (b1, b2)), direct, 1e-12)
    # Time reversal and mirror (S2e): the walk at -G is this one run backwards, P and H exchanged.
    for v, d, g in points:
        a, b = walking(v, d, g), walking(v, d, -g)
        check(f"mirror P/H ({v},{d},{g})", a["pushoff"], b["heelstrike"], 1e-9)
        check(f"mirror v0/v1 ({v},{d},{g})", a["v0"], b["v1"], 1e-9)
        check(f"mirror cost ({v},{d},{g})", a["cost"] - b["cost"], math.sin(g), 1e-9)
        check(f"mirror run ({v},{d},{g})", running(v, d, g)["cost"] - running(v, d, -g)["cost"], math.sin(g), 1e-12)
    # The reversed simulation: start at +phi moving backwards with speed v1, on the mirrored slope.
    for v, d, g in [(0.45, 0.65, 0.08), (0.5, 1.0, -0.2)]:
        a = walking(v, d, g)
        s = simulate_walk(d, -g, a["v1"], a["heelstrike"])
        check(f"reversed sim period ({v},{d},{g})", s["arc_time"], d / v, 1e-8)
        check(f"reversed sim W+ ({v},{d},{g})", s["w_pos"], -a["w_neg"], 1e-8)
        check(f"reversed sim W- ({v},{d},{g})", s["w_neg"], -a["w_pos"], 1e-8)
    # Pendular running (S16): G = 0 against collisional_ref.py, the bounce end, the identity, the
    # mirror image, and RK4 through members.
    for v, d in [(0.7, 1.0), (1.0, 0.8), (1.2, 0.6)]:
        for m in pendular_family(v, d, 0.0, 12)[::3]:
            r = ref.pendular_run(v, d, m["alpha"])
            check(f"pendular G=0 ({v},{d},{m['alpha']:.3f})", m["cost"], r["cost"], 1e-10)
            check(f"pendular G=0 beta ({v},{d})", m["beta"], m["alpha"], 1e-10)
    worst_pr = 0.0
    for v, d, g in [(0.7, 1.0, 0.1), (0.7, 1.0, -0.1), (1.0, 0.8, 0.05), (1.2, 0.6, -0.2), (0.9, 1.0, 0.2)]:
        fam = pendular_family(v, d, g, 12)
        check(f"pendular bounce end ({v},{d},{g})", fam[0]["cost"], running(v, d, g)["cost"], 1e-12)
        for m in fam:
            check(f"pendular identity ({v},{d},{g})", m["w_pos"] + m["w_neg"], d * math.sin(g), 1e-12)
            mm = pendular_member(v, d, -g, m["beta"], m["alpha"], m["flight"])
            check(f"pendular mirror energy ({v},{d},{g})", mm["energy"], 0.0, 1e-12)
            check(f"pendular mirror period ({v},{d},{g})", mm["period"], 0.0, 1e-10)
            check(f"pendular mirror works ({v},{d},{g})", mm["w_pos"], -m["w_neg"], 1e-12)
        for m in fam[1::4]:
            sim = simulate_pendular(d, g, m)
            errs = [abs(sim["arc_time"] - m["arc_time"]), abs(sim["landing"][0] - sim["target"][0]),
                    abs(sim["landing"][1] - sim["target"][1]), abs(sim["tangential"] - m["u0"]),
                    abs(sim["w_pos"] - m["w_pos"]), abs(sim["w_neg"] - m["w_neg"])]
            worst_pr = max(worst_pr, max(errs))
            for i, e in enumerate(errs):
                if not e <= 1e-8:
                    failures.append(f"pendular sim ({v},{d},{g},{m['alpha']:.3f}) quantity {i}: err {e:.2e}")
        last = fam[-1]
        print(f"  pendular ({v},{d},{g}): {len(fam)} members, bounce {fam[0]['cost']:.5f} -> alpha "
              f"{last['alpha']:.4f} (t_f {last['flight']:.4f}) {last['cost']:.5f}; walk {walking(v, d, g)['cost']:.5f}")
    print(f"(c) pendular members through RK4: worst {worst_pr:.1e}")
    print(f"(b) W+ + W- = D sin G: worst {worst['identity']:.1e}")
    print(f"(c) simulation: walking worst {worst['walk_sim']:.1e}, running worst {worst['run_sim']:.1e}")

    # Garcia et al. 1998 (simplest walker, gamma = 0.009; quoted from memory): theta* = 0.20031,
    # dtheta* = -0.19983 just after heel strike.
    d = 2 * math.sin(0.20031)
    p = passive_walking(d, -0.009)
    print(f"Garcia check: D = 2 sin(0.20031) at G = -0.009: v0 = {p['v0']:.5f} (Garcia 0.19983), "
          f"stance time {p['arc_time']:.4f}")
    check("Garcia theta-dot* at gamma = 0.009", p["v0"], 0.19983, 2e-5)
    garcia_period = p["arc_time"]
    for gamma in (1e-3, 1e-4, 1e-5, 1e-6):  # the passive step at that fixed period: phi ~ gamma^(1/3)
        period = lambda dd: passive_walking(dd, -gamma).get("arc_time") or 1e9
        lo, hi = 0.5 * gamma ** (1 / 3), 1.999 * gamma ** (1 / 3)
        dd = ref.bisect(lambda x: period(x) - garcia_period, lo, hi, 80)
        band = passive_step_range(-gamma)
        bs = f"; band of D {band[0]:.3e} .. {band[1]:.4f} = {band[0] / gamma:.3f} gamma .. {band[1] / gamma ** (1 / 3):.4f} gamma^(1/3)" if band else ""
        print(f"  gamma {gamma:g}: period {garcia_period:.4f} at D = {dd:.6f}, phi / gamma^(1/3) = "
              f"{math.asin(dd / 2) / gamma ** (1 / 3):.4f}{bs}")
    for g in (-0.05, -0.1, -0.2, -0.3):
        band = passive_step_range(g)
        print(f"  passive band at G = {g}: " + (f"D in [{band[0]:.4f}, {band[1]:.4f}]" if band else "none (leg in tension)"))
    for d, g in [(0.65, -0.15), (0.5, -0.1)]:
        print(f"  V_passive(D={d}, G={g}; l) for l = 1, 0.9, 0.8, 0.7, 0.6: " +
              ", ".join(str(None if v is None else round(v, 4)) for v in
                        (passive_speed_leg(d, g, l) for l in (1.0, 0.9, 0.8, 0.7, 0.6))))

    # (d) the table.
    table = {}
    print("\n(d)   G      D     V    C_walk    feas     C_run    V_passive(D,G)   optimal collisional")
    for g in (-0.2, -0.1, -0.05, 0.0, 0.05, 0.1, 0.2):
        for d in (0.5, 1.0):
            p = passive_walking(d, g)
            ps = (f"{p['speed']:.5f}" + ("" if p["exists"] else " (leg in tension)")) if p.get("speed") else "-"
            for v in (0.3, 0.5, 1.0):
                w = walking(v, d, g)
                bad = ",".join(k for k, ok in w["checks"].items() if not ok) or "yes"
                cw = f"{w['cost']:.6f}" if w["checks"]["arc"] else "   -    "
                best = optimal_pendular(v, d, g, 24, 30)
                table[(g, d, v)] = best[0]
                print(f"    {g:+.2f}  {d:.1f}  {v:.1f}  {cw}  {bad:10s} {running(v, d, g)['cost']:.6f}  {ps:18s}"
                      f" {best[1]} {best[0]:.6f}")

    for (g, d, v), c in table.items():  # S2e on the optimal collisional gait
        if g > 0:
            check(f"S2e table ({v},{d},{g})", c - table[(-g, d, v)], math.sin(g), 1e-6)

    # S21: the weighted cost of the optimal collisional gait against slope (Minetti's efficiencies).
    points8 = [(0.45, 0.65), (0.4, 0.6), (0.5, 0.7), (0.4, 0.7), (0.5, 0.6)]
    if "--quick" in sys.argv:
        points8 = points8[:1]
    weights = (4.0, 1 / 1.2)
    print("\nS21: C_w = 4 W+/D + |W-|/(1.2 D) of the optimal collisional gait against G")
    shown = (-0.3, -0.2, -0.15, -0.1, -0.05, 0.0, 0.05, 0.1, 0.2, 0.3)
    for v, d in points8:
        cache = {}
        def best(g):
            if g not in cache:
                cache[g] = optimal_pendular(v, d, g, 16, 24)
            return cache[g]
        cw = lambda g: weighted_cost(best(g)[0], g, weights)
        grid = [-0.3 + 0.01 * i for i in range(61)]
        vals = [cw(g) for g in grid]
        i = min(range(len(grid)), key=lambda k: vals[k])
        lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, len(grid) - 1)]
        for _ in range(30):
            m1, m2 = lo + (hi - lo) / 3, hi - (hi - lo) / 3
            if cw(m1) < cw(m2):
                hi = m2
            else:
                lo = m1
        gmin = 0.5 * (lo + hi)
        gp = ref.bisect(lambda g: walking(v, d, g)["pushoff"], -0.45, 0.0, 60)
        zero = max((g for g in grid if best(g)[0] < 1e-9), default=None)
        print(f"  V={v} D={d}: min C_w = {cw(gmin):.5f} at G = {gmin:+.4f} ({100 * math.tan(gmin):+.1f} % grade), "
              f"gait {best(gmin)[1]}, C = {best(gmin)[0]:.5f}; walk's passive slope {gp:+.4f} "
              f"({100 * math.tan(gp):+.1f} %); C = 0 on the grid for G <= {zero}")
        print("    G:    " + " ".join(f"{g:+.3f}" for g in shown))
        print("    C_w:  " + " ".join(f"{cw(g):.4f}" for g in shown))
        print("    C:    " + " ".join(f"{best(g)[0]:.4f}" for g in shown))
        print("    gait: " + " ".join(best(g)[1][:4] for g in shown))
        for g in shown:  # S2e on the optimum
            check(f"S2e optimum ({v},{d},{g})", best(g)[0] - best(-g)[0], math.sin(g), 1e-6)

    if failures:
        print("\nFAILED:\n  " + "\n  ".join(failures))
        return 1
    print("\nall checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
