"""The collisional gaits of docs/collisional.md, evaluated independently of analytic/collisional.cc.

Pure Python (no numpy): the arc time by Simpson's rule after a substitution that removes the peak at
the top of the arc (instead of the C++ elliptic integrals), roots by bisection (instead of TOMS 748),
the pendular optimum by a scan and a golden-section search (instead of 48 samples and Brent).
Units m = g = l_max = 1.
"""
import math


def arc_time(v_top, phi, panels=200):
    """T = int_{-phi}^{phi} dtheta / sqrt(v_top^2 + 4 sin^2(theta/2)) (W3, with a + 2 = v_top^2 + 4).

    With sin(theta/2) = (v_top/2) sinh(s) the integrand becomes 1 / cos(theta/2), smooth, and
    T = 2 int_0^S ds / sqrt(1 - (v_top/2)^2 sinh^2 s), S = asinh(2 sin(phi/2) / v_top).
    """
    if phi == 0:
        return 0.0
    upper = math.asinh(2 * math.sin(phi / 2) / v_top)
    h = upper / panels
    f = lambda s: 1.0 / math.sqrt(max(1.0 - (0.5 * v_top * math.sinh(s)) ** 2, 1e-300))
    total = f(0.0) + f(upper)
    for i in range(1, panels):
        total += (4 if i % 2 else 2) * f(i * h)
    return 2 * total * h / 3


def bisect(g, lo, hi, iterations=200):
    """The root of an increasing g on [lo, hi], by bisection to the last bit."""
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        if mid in (lo, hi):
            break
        if g(mid) > 0:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi)


def walking(speed, step):
    """Inverted-pendulum walking (W1-W4): cost, push-off speed V_I, half angle phi, feasibility."""
    phi = math.asin(step / 2)
    # The arc time falls as the top speed grows: solve T = D/V in log v_top.
    log_top = bisect(lambda x: step / speed - arc_time(math.exp(x), phi), -30.0, 5.0, 56)
    v_top = math.exp(log_top)
    vi2 = v_top ** 2 + 2 - 2 * math.cos(phi)
    return {"cost": step * vi2 / (8 - 2 * step ** 2), "pushoff_speed": math.sqrt(vi2), "angle": phi,
            "feasible": vi2 <= math.cos(phi)}


def impulsive_running(speed, step):
    return step / (8 * speed ** 2)


def pendular_run(speed, step, phi):
    """The pendular-running member at angle phi (P1-P4)."""
    period = step / speed
    gap = step - 2 * math.sin(phi)  # horizontal flight distance

    def flight(u):  # P2: v_x from cos(phi) v_x^2 - u v_x - gap sin(phi) / 2 = 0
        c = math.cos(phi)
        vx = (u + math.sqrt(u * u + 2 * c * gap * math.sin(phi))) / (2 * c)
        return vx, gap / vx

    if phi == 0:
        vx, tf, u, t_arc = speed, period, speed, 0.0
    else:
        def excess(x):  # T_arc + t_f - D/V, decreasing in the top speed
            v_top = math.exp(x)
            u = math.sqrt(v_top ** 2 + 2 - 2 * math.cos(phi))
            return period - arc_time(v_top, phi) - flight(u)[1]
        v_top = math.exp(bisect(excess, -30.0, 5.0, 56))
        u = math.sqrt(v_top ** 2 + 2 - 2 * math.cos(phi))
        vx, tf = flight(u)
        t_arc = period - tf
    vy = tf / 2
    impulse = vx * math.sin(phi) + vy * math.cos(phi)
    return {"cost": impulse ** 2 / (2 * step), "angle": phi, "arc_speed": u, "pushoff_impulse": impulse,
            "flight_fraction": tf / period, "arc_time": t_arc,
            "feasible": phi == 0 or math.cos(phi) - u * u >= 0}


def optimal_pendular_run(speed, step, samples=16, iterations=48):
    """The cheapest feasible member over phi in [0, asin(D/2)]: a scan, then golden section."""
    top = math.asin(step / 2)
    cost = lambda phi: (lambda r: r["cost"] if r["feasible"] else math.inf)(pendular_run(speed, step, phi))
    grid = [top * i / samples for i in range(samples + 1)]
    values = [cost(p) for p in grid]
    best = min(range(len(grid)), key=lambda i: values[i])
    a, b = grid[max(best - 1, 0)], grid[min(best + 1, samples)]
    g = (math.sqrt(5) - 1) / 2
    c, d = b - g * (b - a), a + g * (b - a)
    fc, fd = cost(c), cost(d)
    for _ in range(iterations):
        if fc < fd:
            b, d, fd = d, c, fc
            c = b - g * (b - a)
            fc = cost(c)
        else:
            a, c, fc = c, d, fd
            d = a + g * (b - a)
            fd = cost(d)
    candidates = [(values[0], 0.0), (values[-1], top), (min(fc, fd), c if fc < fd else d)]
    value, phi = min(candidates)
    return pendular_run(speed, step, phi)


def flat_walking(step):
    height = math.sqrt(1 - step ** 2 / 4)
    return {"cost": step / (8 * height), "height": height}


def optimal(speed, step):
    """The analytic label and cost of the optimal collisional gait (docs/collisional.md)."""
    run = optimal_pendular_run(speed, step)
    top = math.asin(step / 2)
    if abs(run["angle"] - top) <= 1e-6 * top:
        return "walking", run["cost"]
    if run["angle"] <= 1e-6 * top:
        return "impulsive_running", run["cost"]
    return "pendular_running", run["cost"]
