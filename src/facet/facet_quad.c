/*
 * facet_quad.c -- the facet integral by adaptive quadrature: the reference
 * the closed form (facet_field.c) is measured against.
 *
 *     E(x) = integral_0^1 E0 g(r(t)) exp(i (k r(t) + phi + psi t)) dt,
 *     r(t) = |p + t L|,  p = P1 - X,
 * with r(t) exact.  The large phase k |p| (~1e6 rad) is taken out in front;
 * what is integrated is exp(i (k (r(t) - |p|) + psi t)) g(r(t)), with
 *     r(t) - |p| = (2 t p.L + t^2 |L|^2) / (r(t) + |p|)
 * (no cancellation).  Globally adaptive Gauss-Kronrod 7-15 (QUADPACK's
 * QAG strategy): the interval with the largest error estimate |K15 - G7| is
 * bisected until the sum of the estimates is below the tolerance.  For the
 * smooth integrands here (at most ~k|L| / 2pi oscillations) the estimate is
 * pessimistic: K15 is far more accurate than |K15 - G7| claims.
 *
 * Reference: R. Piessens et al., QUADPACK (1983), routine QK15; the nodes
 * and weights below are QUADPACK's.
 */
#include "scanplane/facet.h"
#include "facet/facet_internal.h"

#include <math.h>
#include <stdlib.h>

static const double XGK[8] = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.000000000000000000000000000000000};
static const double WGK[8] = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
static const double WG[4] = {
    0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
    0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

typedef struct quad_problem {
    double px, pz, lx, lz, p, k, psi, alpha;
} quad_problem;

static double complex integrand(const quad_problem *q, double t)
{
    double dx = q->px + t * q->lx, dz = q->pz + t * q->lz, r = hypot(dx, dz);
    double dr = (2.0 * t * (q->px * q->lx + q->pz * q->lz) +
                 t * t * (q->lx * q->lx + q->lz * q->lz)) / (r + q->p);
    double g = q->alpha == -1.0 ? 1.0 / r : q->alpha == -0.5 ? 1.0 / sqrt(r) : 1.0;
    return g * cexp(I * (q->k * dr + q->psi * t));
}

typedef struct quad_interval {
    double a, b, err;
    double complex val;
} quad_interval;

static quad_interval gk15(const quad_problem *q, double a, double b)
{
    double c = 0.5 * (a + b), h = 0.5 * (b - a);
    double complex fc = integrand(q, c), k15 = WGK[7] * fc, g7 = WG[3] * fc;
    for (int j = 0; j < 7; j++) {
        double complex f = integrand(q, c - h * XGK[j]) + integrand(q, c + h * XGK[j]);
        k15 += WGK[j] * f;
        if (j & 1)
            g7 += WG[j / 2] * f;
    }
    quad_interval iv = {a, b, cabs(k15 - g7) * h, k15 * h};
    return iv;
}

sp_status sp_facet_field_quadrature(const sp_display *d, const sp_emitter *e,
                                    double x, double tol, double *re, double *im)
{
    enum { MAX_INTERVALS = 4000 };
    quad_problem q;
    q.px = e->x - x;
    q.pz = e->z;
    q.lx = e->kind == SP_EMIT_FACET ? e->x2 - e->x : 0.0;
    q.lz = e->kind == SP_EMIT_FACET ? e->z2 - e->z : 0.0;
    q.p = hypot(q.px, q.pz);
    q.k = sp_display_k(d);
    q.psi = e->kind == SP_EMIT_FACET ? e->tilt : 0.0;
    q.alpha = fc_falloff_alpha(d);
    /* The integrand's largest modulus is g at the point of the facet
     * nearest X (g falls with r). */
    double ll = q.lx * q.lx + q.lz * q.lz, tn = 0.0;
    if (ll > 0)
        tn = fmin(1.0, fmax(0.0, -(q.px * q.lx + q.pz * q.lz) / ll));
    double rmin = hypot(q.px + tn * q.lx, q.pz + tn * q.lz);
    double gmax = q.alpha == -1.0 ? 1.0 / rmin : q.alpha == -0.5 ? 1.0 / sqrt(rmin) : 1.0;
    double goal = fmax(tol, 1e-14) * gmax;
    quad_interval *iv = malloc(MAX_INTERVALS * sizeof *iv);
    if (!iv)
        return SP_ERR_NOMEM;
    int n = 1;
    iv[0] = gk15(&q, 0.0, 1.0);
    double err = iv[0].err;
    while (err > goal && n < MAX_INTERVALS) {
        int w = 0;
        for (int i = 1; i < n; i++)
            if (iv[i].err > iv[w].err)
                w = i;
        double mid = 0.5 * (iv[w].a + iv[w].b);
        quad_interval left = gk15(&q, iv[w].a, mid), right = gk15(&q, mid, iv[w].b);
        iv[w] = left;
        iv[n++] = right;
        err = 0.0;
        for (int i = 0; i < n; i++)
            err += iv[i].err;
    }
    double complex sum = 0.0;
    for (int i = 0; i < n; i++)
        sum += iv[i].val;
    free(iv);
    sum *= e->amplitude * cexp(I * (q.k * q.p + e->phase));
    *re = creal(sum);
    *im = cimag(sum);
    return err <= goal ? SP_OK : SP_ERR_RANGE;
}
