/*
 * fringe_ref.c -- the reference backend: the object sum evaluated directly,
 * sample by sample, in double precision with libm:
 *     U(x_i) += a(x_i) r^alpha exp(i (k r + phi - k x_i sin(theta))),
 *     r = sqrt((x_i - x0)^2 + z0^2),
 * over each visible run of each emitter (fringe.c resolves the runs).
 * Obviously correct by construction; it is what the fast backend and the
 * benchmark are measured against.  Reference: scanplane.h conventions.
 */
#include "fringe/fringe_internal.h"
#include "fringe/fringe_knots.h"

#include <math.h>

/* g(r) = r^alpha for the three fall-offs. */
static double falloff(double alpha, double r)
{
    if (alpha == -1.0)
        return 1.0 / r;
    if (alpha == -0.5)
        return 1.0 / sqrt(r);
    return 1.0;
}

/* Amplitude a(x) at the samples i0 .. i0+n-1 of one run. */
static double run_amplitude(const fr_setup *s, const sp_emitter *e,
                            const fr_runs *it, const float *custom, int i0,
                            int k)
{
    switch (e->amp.kind) {
    case SP_AMP_LINEAR:
        return fr_linear_amplitude(e, it->x_lo, it->x_hi, fr_sample_x(s, i0 + k));
    case SP_AMP_CUSTOM:
        return custom[k];
    case SP_AMP_KNOTS:
        return fr_knots_eval(e, it->x_lo, it->x_hi, fr_sample_x(s, i0 + k));
    default:
        return e->amplitude;
    }
}

static void reference_run(const fr_setup *s, const sp_emitter *e,
                          const fr_runs *it, int i0, int n, fr_work *w)
{
    if (e->amp.kind == SP_AMP_CUSTOM)
        e->amp.fill(e, e->amp.params, it->x_lo, it->x_hi, fr_sample_x(s, i0),
                    s->pitch, n, w->amp);
    for (int k = 0; k < n; k++) {
        double x = fr_sample_x(s, i0 + k);
        double dx = x - e->x;
        double r = sqrt(dx * dx + e->z * e->z);
        double a = run_amplitude(s, e, it, w->amp, i0, k) * falloff(s->alpha, r);
        double phase = s->k * r + e->phase - s->k * x * s->sin_theta;
        w->dre[i0 + k] += a * cos(phase);
        if (s->full)
            w->dim[i0 + k] += a * sin(phase);
    }
}

void fr_accumulate_reference(const fr_setup *s, const sp_line *line,
                             fr_work *w)
{
    for (int j = 0; j < line->count; j++) {
        const sp_emitter *e = &line->pts[j];
        fr_runs it;
        int i0, n;
        if (!fr_runs_begin(&it, s, e))
            continue;
        while (fr_runs_next(&it, &i0, &n))
            reference_run(s, e, &it, i0, n, w);
    }
}
