#!/usr/bin/env python3
"""fit_sincos.py -- generator of the sin/cos polynomials of the fast kernels.

Interpolates f(y) = sin(sqrt(y))/sqrt(y) and cos(sqrt(y)) at Chebyshev nodes
of y = h^2 in [0, (pi/2)^2] (near-minimax), prints the monomial
coefficients in y and the maximum error on a fine grid (fringe_horner.c);
then cos(2 pi w) and sin(2 pi w)/w in y = w^2 on [0, 1/4] (fringe_fast.c,
whose float evaluation errors are measured in tests/fringe).  Pure Python.
Run: python3 src/fringe/fit_sincos.py
"""
import math
def solve(A,b):
    n=len(b); M=[row[:]+[b[i]] for i,row in enumerate(A)]
    for c in range(n):
        p=max(range(c,n),key=lambda r:abs(M[r][c])); M[c],M[p]=M[p],M[c]
        for r in range(n):
            if r!=c:
                f=M[r][c]/M[c][c]
                for k in range(c,n+1): M[r][k]-=f*M[c][k]
    return [M[i][n]/M[i][i] for i in range(n)]
L=(math.pi/2)**2
def fit(f,deg):
    n=deg+1
    nodes=[L/2*(1+math.cos((2*i+1)*math.pi/(2*n))) for i in range(n)]
    A=[[y**j for j in range(n)] for y in nodes]
    return solve(A,[f(y) for y in nodes])
def err(f,c):
    m=0
    for i in range(1,20001):
        y=L*i/20000
        v=sum(cj*y**j for j,cj in enumerate(c))
        m=max(m,abs(v-f(y)))
    return m
fs=lambda y: math.sin(math.sqrt(y))/math.sqrt(y)
fc=lambda y: math.cos(math.sqrt(y))
for deg in (4,5):
    c=fit(fs,deg); print("sin deg",deg, ["%.9e"%x for x in c], "relerr(sin/h)=%.3g"%err(fs,c))
for deg in (4,5):
    c=fit(fc,deg); print("cos deg",deg, ["%.9e"%x for x in c], "err=%.3g"%err(fc,c))

# The recurrence kernel (fringe_fast.c) works in turns: with w in [-1/2, 1/2]
# and y = w^2, cos(2 pi w) = C(y) and sin(2 pi w) = w S(y), degree 5 in y,
# interpolated at Chebyshev nodes of y in [0, 1/4].
L=0.25
def fit_turns(f,deg):
    n=deg+1
    nodes=[L/2*(1+math.cos((2*i+1)*math.pi/(2*n))) for i in range(n)]
    A=[[y**j for j in range(n)] for y in nodes]
    return solve(A,[f(y) for y in nodes])
def err_turns(f,c):
    m=0
    for i in range(1,20001):
        y=L*i/20000
        m=max(m,abs(sum(cj*y**j for j,cj in enumerate(c))-f(y)))
    return m
ftc=lambda y: math.cos(2*math.pi*math.sqrt(y))
fts=lambda y: math.sin(2*math.pi*math.sqrt(y))/math.sqrt(y)
c=fit_turns(ftc,5); print("cos(2 pi w) deg 5 in w^2", ["%.9e"%x for x in c], "err=%.3g"%err_turns(ftc,c))
c=fit_turns(fts,5); print("sin(2 pi w)/w deg 5 in w^2", ["%.9e"%x for x in c], "err=%.3g"%err_turns(fts,c))
