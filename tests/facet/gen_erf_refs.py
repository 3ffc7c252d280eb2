#!/usr/bin/python3
"""Reference values of erf(z) for tests/facet/test_facet_erf.c, computed with
mpmath at 40 significant digits (independent of libcerf).  Debian:
python3-mpmath.  Run: /usr/bin/python3 tests/facet/gen_erf_refs.py"""
import mpmath as mp
mp.mp.dps = 40
e45 = mp.exp(1j * mp.pi / 4)
zs = [0.5, -1.25, 1 + 1j, -2 + 0.5j, 3 - 3j, 0.3 - 4j, 10 + 0.1j, -5 - 5j,
      1e-3 + 1e-3j, 6 + 6.5j, 0.02 - 0.7j, -0.9 + 2.2j, 4.5 + 0.25j]
for r in [0.1, 0.5, 1, 2, 3, 5, 8, 20]:
    zs.append(complex(e45 * r))
    zs.append(complex(mp.conj(e45) * r))
for z in zs:
    z = mp.mpc(z)
    w = mp.erf(z)
    print("    {%.17g, %.17g, %.17g, %.17g}," % (z.real, z.imag, w.real, w.imag))
