/*
 * xform.c -- 4x4 affine transforms on column vectors (p' = M p) and their
 * composition from step lists.
 *
 * A list [s1, s2, ..., sn] means "s1 first": M = Sn ... S2 S1.
 * rotate {axis, deg, about c}: T(c) R(axis, deg) T(-c), R by the right-hand
 * rule (positive degrees turn y toward z about x, z toward x about y,
 * x toward y about z).
 */
#include "scanplane.h"

#include <math.h>
#include <string.h>

void sp_xform_identity(sp_xform *t)
{
    memset(t, 0, sizeof *t);
    for (int i = 0; i < 4; i++)
        t->m[i][i] = 1.0;
}

void sp_xform_mul(const sp_xform *a, const sp_xform *b, sp_xform *out)
{
    sp_xform r;
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            double s = 0;
            for (int k = 0; k < 4; k++)
                s += a->m[i][k] * b->m[k][j];
            r.m[i][j] = s;
        }
    *out = r;
}

static void rotation(char axis, double deg, sp_xform *t)
{
    sp_xform_identity(t);
    double a = deg * (M_PI / 180.0), c = cos(a), s = sin(a);
    /* (i, j): the plane turned, i toward j for positive angles. */
    int i = axis == 'x' ? 1 : axis == 'y' ? 2 : 0;
    int j = axis == 'x' ? 2 : axis == 'y' ? 0 : 1;
    t->m[i][i] = c;
    t->m[i][j] = -s;
    t->m[j][i] = s;
    t->m[j][j] = c;
}

void sp_xform_step(const sp_xstep *s, sp_xform *out)
{
    sp_xform_identity(out);
    switch (s->kind) {
    case SP_XS_SCALE:
        for (int k = 0; k < 3; k++)
            out->m[k][k] = s->v[k];
        break;
    case SP_XS_TRANSLATE:
        for (int k = 0; k < 3; k++)
            out->m[k][3] = s->v[k];
        break;
    case SP_XS_ROTATE: {
        sp_xform r;
        rotation(s->axis, s->deg, &r);
        /* T(c) R T(-c): the translation column is c - R c. */
        for (int i = 0; i < 3; i++) {
            double rc = 0;
            for (int k = 0; k < 3; k++)
                rc += r.m[i][k] * s->v[k];
            r.m[i][3] = s->v[i] - rc;
        }
        *out = r;
        break;
    }
    }
}

void sp_xform_steps(const sp_xstep *steps, int n, sp_xform *out)
{
    sp_xform_identity(out);
    for (int i = 0; i < n; i++) {
        sp_xform s;
        sp_xform_step(&steps[i], &s);
        sp_xform_mul(&s, out, out); /* later steps act after earlier ones */
    }
}

sp_vec3 sp_xform_point(const sp_xform *t, sp_vec3 p)
{
    const double (*m)[4] = t->m;
    return (sp_vec3){m[0][0] * p.x + m[0][1] * p.y + m[0][2] * p.z + m[0][3],
                     m[1][0] * p.x + m[1][1] * p.y + m[1][2] * p.z + m[1][3],
                     m[2][0] * p.x + m[2][1] * p.y + m[2][2] * p.z + m[2][3]};
}

double sp_xform_det3(const sp_xform *t)
{
    const double (*m)[4] = t->m;
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
           m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}
