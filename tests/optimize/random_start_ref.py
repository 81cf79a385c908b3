#!/usr/bin/env python3
"""RandomStart (optimize/starts.cc) from the C++ standard's own definitions, independently of any
standard library: std::seed_seq::generate ([rand.util.seedseq]) seeding std::mt19937_64
([rand.eng.mers], [rand.predef]), 53-bit uniforms. Prints the golden values of
tests/optimize/solve_test.cc, StartsFollowFromTheSeedAlone: python3 tests/optimize/random_start_ref.py
"""
import math

M32, M64 = (1 << 32) - 1, (1 << 64) - 1


def seed_seq_generate(seeds, n):
    """[rand.util.seedseq] generate() of n 32-bit words from the seed sequence `seeds`."""
    b = [0x8B8B8B8B] * n
    s = len(seeds)
    t = 11 if n >= 623 else 7 if n >= 68 else 5 if n >= 39 else 3 if n >= 7 else (n - 1) // 2
    p = (n - t) // 2
    q = p + t
    m = max(s + 1, n)
    T = lambda x: x ^ (x >> 27)
    for k in range(m):
        r1 = (1664525 * T(b[k % n] ^ b[(k + p) % n] ^ b[(k - 1) % n])) & M32
        r2 = (r1 + (s if k == 0 else (k % n + seeds[k - 1]) if k <= s else k % n)) & M32
        b[(k + p) % n] = (b[(k + p) % n] + r1) & M32
        b[(k + q) % n] = (b[(k + q) % n] + r2) & M32
        b[k % n] = r2
    for k in range(m, m + n):
        r3 = (1566083941 * T((b[k % n] + b[(k + p) % n] + b[(k - 1) % n]) & M32)) & M32
        r4 = (r3 - k % n) & M32
        b[(k + p) % n] ^= r3
        b[(k + q) % n] ^= r4
        b[k % n] = r4
    return b


class MT19937_64:
    n, m, r = 312, 156, 31
    a, u, d, s, b, t, c, l = (0xB5026F5AA96619E9, 29, 0x5555555555555555, 17, 0x71D67FFFEDA60000, 37,
                              0xFFF7EEE000000000, 43)

    def __init__(self, seed=None, seeds=None):
        if seeds is None:  # integer seed, [rand.eng.mers] 8
            x = [seed & M64]
            for i in range(1, self.n):
                x.append((6364136223846793005 * (x[-1] ^ (x[-1] >> 62)) + i) & M64)
        else:  # seed sequence, k = 2 words per state element
            w = seed_seq_generate(seeds, 2 * self.n)
            x = [w[2 * i] | (w[2 * i + 1] << 32) for i in range(self.n)]
            if x[0] >> self.r == 0 and not any(x[1:]):
                x[0] = 1 << 63
        self.x, self.i = x, self.n

    def __call__(self):
        if self.i >= self.n:
            upper, lower = M64 ^ ((1 << self.r) - 1), (1 << self.r) - 1
            for k in range(self.n):
                y = (self.x[k] & upper) | (self.x[(k + 1) % self.n] & lower)
                self.x[k] = self.x[(k + self.m) % self.n] ^ (y >> 1) ^ (self.a if y & 1 else 0)
            self.i = 0
        y = self.x[self.i]
        self.i += 1
        y ^= (y >> self.u) & self.d
        y ^= (y << self.s) & self.b & M64
        y ^= (y << self.t) & self.c & M64
        return y ^ (y >> self.l)


def random_start(speed, step, intervals, min_stance, force_min, force_max, seed, index):
    rng = MT19937_64(seeds=[seed & M32, seed >> 32, index])
    uniform = lambda lo, hi: lo + (hi - lo) * float(rng() >> 11) * 2.0 ** -53
    period = step / speed
    x0 = uniform(-0.6, 0.0)
    y0 = uniform(0.7, 1.0) * math.sqrt(1.0 - x0 * x0)
    xdot0 = uniform(0.5, 1.5) * speed
    ydot0 = uniform(-0.5, 0.5)
    stance = max(uniform(0.1, 1.0) * period, min_stance)
    mean_force = period / stance
    forces = [min(max(uniform(0.0, 2.0 * mean_force), force_min), force_max) for _ in range(intervals + 1)]
    return [x0, xdot0, y0, ydot0] + forces + [stance]


if __name__ == "__main__":
    # [rand.predef]: the 10000th output of a default-constructed mt19937_64 is 9981545732273789042.
    g = MT19937_64(seed=5489)
    for _ in range(9999):
        g()
    assert g() == 9981545732273789042
    # GaitProblem's defaults: V = D = 0.5, N = 16, epsilon = 1e-3, F in [0, 1000].
    for seed, index in ((42, 3), (1 << 40 | 7, 0)):
        print(seed, index, ", ".join(repr(v) for v in random_start(0.5, 0.5, 16, 1e-3, 0.0, 1000.0, seed, index)))
