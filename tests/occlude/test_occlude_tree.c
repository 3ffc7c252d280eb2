/*
 * test_occlude_tree.c -- the per-scanplane mask hierarchy of the fast
 * occlusion path (occlude_tree.c), checked structurally against a brute
 * force on the masks of real meshes (a torus, a sphere, a box behind them),
 * in their order and shuffled, with extra masks that cannot chain (reaching
 * z > 0, degenerate, three ends at one point):
 *   - the linking: two masks are neighbours in a chain exactly when one end
 *     of each meets at a point where no third chain-candidate end lies;
 *   - the arrays by position that occlude_fast.c reads instead of the masks:
 *     the ends (ax .. bz), the lengths, the end of each run of linked masks
 *     (runend), and the chains' vertices in chain order (vfirst, vx, vz):
 *     a fast piece's vertices are copied from there, so a wrong vertex or
 *     an off-by-one would change the visible regions.
 */
#include "harness.h"
#include "occlude/occlude_internal.h"
#include "occlude/occlude_tree.h"
#include "scanplane.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define EPS 1e-9

static void place(sp_mesh *m, double ay, sp_vec3 t)
{
    double c = cos(ay), s = sin(ay);
    for (int v = 0; v < m->nverts; v++) {
        sp_vec3 p = m->vert[v];
        m->vert[v] = (sp_vec3){c * p.x + s * p.z + t.x, p.y + t.y, -s * p.x + c * p.z + t.z};
    }
}

static int same_end(const sp_mask *a, int ea, const sp_mask *b, int eb)
{
    double ax = ea ? a->x1 : a->x0, az = ea ? a->z1 : a->z0;
    double bx = eb ? b->x1 : b->x0, bz = eb ? b->z1 : b->z0;
    return ax == bx && az == bz;
}

static int candidate(const sp_mask *m)
{
    return fabs(m->x0) <= 1e12 && fabs(m->x1) <= 1e12 && fabs(m->z0) <= 1e12 &&
           fabs(m->z1) <= 1e12 && m->z0 <= 0 && m->z1 <= 0 && occ_mask_len(m) > EPS;
}

/* Ends of chain candidates among v[0..n-1] at end e of mask i (itself
 * included). */
static int ends_at(const sp_mask *v, int n, int i, int e)
{
    int c = 0;
    for (int k = 0; k < n; k++)
        if (candidate(&v[k]))
            c += same_end(&v[i], e, &v[k], 0) + same_end(&v[i], e, &v[k], 1);
    return c;
}

/* 1 when the tree positions p and q are adjacent and linked. */
static int adjacent(const occ_tree *t, int p, int q)
{
    int a = p < q ? p : q, b = p < q ? q : p;
    return b == a + 1 && t->link[a];
}

/* 1 when p and q are the first and the last position of one run of linked
 * masks whose first and last vertices coincide: a closed loop when exactly
 * two ends meet there (the tree does not say; the brute force does). */
static int run_ends_meet(const occ_tree *t, int p, int q)
{
    int a = p < q ? p : q, b = p < q ? q : p;
    if (b - a < 1 || t->runend[a] != b + 1 || (a > 0 && t->link[a - 1]))
        return 0;
    int va = t->vfirst[a], vb = t->vfirst[b] + 1;
    return va >= 0 && t->vx[va] == t->vx[vb] && t->vz[va] == t->vz[vb];
}

/* The checks on the tree of v[0..n-1]; returns its number of links. */
static int check_tree(const sp_mask *v, int n)
{
    occ_tree t;
    memset(&t, 0, sizeof t);
    CHECK(occ_tree_build(&t, v, n, EPS) == SP_OK);
    CHECK(t.nmask == n);
    int *posof = malloc((size_t)n * sizeof *posof);
    char *seen = calloc((size_t)n, 1);
    for (int p = 0; p < t.nmask; p++) { /* position -> input mask (distinct masks) */
        int found = -1;
        for (int i = 0; i < n && found < 0; i++)
            if (!seen[i] && !memcmp(&v[i], &t.mask[p], sizeof v[i]))
                found = i;
        CHECK(found >= 0);
        if (found >= 0)
            seen[found] = 1, posof[found] = p;
    }
    int bad_soa = 0, bad_run = 0, bad_vert = 0;
    for (int p = 0; p < t.ntree; p++) {
        const sp_mask *m = &t.mask[p];
        bad_soa += !(t.ax[p] == m->x0 && t.az[p] == m->z0 && t.bx[p] == m->x1 &&
                     t.bz[p] == m->z1 && t.len[p] == occ_mask_len(m));
        bad_run += !(t.runend[p] > p && t.runend[p] <= t.ntree);
        bad_run += t.link[p] ? !(p + 1 < t.ntree && t.runend[p + 1] == t.runend[p])
                             : t.runend[p] != p + 1;
        if (candidate(m) != (t.vfirst[p] >= 0)) {
            bad_vert++;
            continue;
        }
        if (t.vfirst[p] < 0)
            continue;
        int a = t.vfirst[p]; /* its two ends, in chain order */
        int fwd = t.vx[a] == m->x0 && t.vz[a] == m->z0 && t.vx[a + 1] == m->x1 &&
                  t.vz[a + 1] == m->z1;
        int bwd = t.vx[a] == m->x1 && t.vz[a] == m->z1 && t.vx[a + 1] == m->x0 &&
                  t.vz[a + 1] == m->z0;
        bad_vert += !(fwd || bwd) || (t.link[p] && t.vfirst[p + 1] != a + 1);
    }
    CHECK_MSG(bad_soa == 0, "%d positions with wrong ends or length", bad_soa);
    CHECK_MSG(bad_run == 0, "%d positions with a wrong run end", bad_run);
    CHECK_MSG(bad_vert == 0, "%d positions with wrong chain vertices", bad_vert);
    int bad_link = 0, links = 0;
    for (int i = 0; i < n; i++) { /* linked exactly where two ends meet */
        if (!candidate(&v[i]))
            continue;
        for (int k = i + 1; k < n; k++) {
            if (!candidate(&v[k]))
                continue;
            int meet = 0;
            for (int e = 0; e < 2; e++)
                for (int f = 0; f < 2; f++)
                    meet |= same_end(&v[i], e, &v[k], f) && ends_at(v, n, i, e) == 2;
            int adj = adjacent(&t, posof[i], posof[k]);
            int loop = run_ends_meet(&t, posof[i], posof[k]);
            links += adj || (loop && meet);
            bad_link += meet ? !(adj || loop) : adj;
        }
    }
    CHECK_MSG(bad_link == 0, "%d pairs linked wrongly (%d links)", bad_link, links);
    free(posof);
    free(seen);
    occ_tree_free(&t);
    return links;
}

TEST(tree_links_and_arrays)
{
    sp_context ctx;
    sp_context_init(&ctx);
    sp_display d;
    sp_display_default(&d);
    d.scanplanes = 8;
    sp_mesh m[3];
    CHECK(sp_mesh_torus(&ctx, 5, 1.5, 48, 16, &m[0]) == SP_OK);
    CHECK(sp_mesh_sphere(&ctx, 4, 40, 20, &m[1]) == SP_OK);
    CHECK(sp_mesh_box(&ctx, 20, 20, 2, &m[2]) == SP_OK);
    place(&m[0], 0.3, (sp_vec3){-2, 0.1, -40});
    place(&m[1], 0.2, (sp_vec3){3, 0.2, -34});
    place(&m[2], 0.1, (sp_vec3){0, 0, -55});
    sp_occlude_opts o;
    sp_occlude_opts_default(&o);
    sp_maskset ms;
    CHECK(sp_slice_masks(&ctx, &d, m, 3, &o, &ms) == SP_OK);
    unsigned long long seed = 12345;
    int lines = 0, links = 0, masks = 0;
    for (int j = 0; j < ms.nlines; j++) {
        int n = ms.lines[j].count;
        if (n < 4)
            continue;
        lines++;
        sp_mask *v = malloc((size_t)(n + 4) * sizeof *v);
        memcpy(v, ms.lines[j].v, (size_t)n * sizeof *v);
        links += check_tree(v, n);
        masks += n;
        /* masks that cannot chain, and a third end at a chain vertex */
        v[n] = v[0], v[n].z0 = 1;                      /* reaches z > 0  */
        v[n + 1] = v[1], v[n + 1].x1 = v[n + 1].x0, v[n + 1].z1 = v[n + 1].z0; /* degenerate */
        v[n + 2] = v[2], v[n + 2].x1 = v[2].x0 + 0.5; /* its end 0 meets two others */
        v[n + 3] = v[3], v[n + 3].x0 = v[3].x0 + 0.25, v[n + 3].x1 = v[3].x1 + 0.25;
        for (int i = n + 3; i > 0; i--) { /* shuffled */
            seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
            int k = (int)((seed >> 33) % (unsigned long long)(i + 1));
            sp_mask x = v[i];
            v[i] = v[k], v[k] = x;
        }
        check_tree(v, n + 4);
        free(v);
    }
    CHECK(lines >= 4);
    CHECK_MSG(links > masks / 2, "%d links for %d masks", links, masks); /* they do chain */
    sp_maskset_free(&ms);
    for (int k = 0; k < 3; k++)
        sp_mesh_free(&m[k]);
}

int main(void)
{
    RUN(tree_links_and_arrays);
    return sp_test_summary();
}
