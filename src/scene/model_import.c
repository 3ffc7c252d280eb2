/*
 * model_import.c -- Assimp's import in the guarded worker, the meshes back
 * as plain arrays (model_import.h; design in docs/robustness.md).
 *
 * The worker serialises what the caller may read -- per mesh its name,
 * primitive types, material index, vertices, optional normals and first
 * colour set, and faces -- into a flat little table in native byte order
 * (parent and worker are the same program on the same machine):
 *
 *   u32 nmeshes
 *   per mesh: wire_mesh header, then float xyz[3 nv], [float n[3 nv]],
 *             [float rgba[4 nv]], u32 counts[nf], u32 index[ni]
 *
 * The parent reads it back as untrusted too: every count is checked
 * against the bytes that remain before anything is allocated, every index
 * against the vertex count, every coordinate for being finite.
 */
#include "scene/model_import.h"
#include "core/guard.h"

#include <assimp/cimport.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    char name[64];
    uint32_t primitive_types;
    int32_t material;
    uint32_t nverts, nfaces;
    uint64_t nindices;
    uint32_t has_normals, has_colors;
} wire_mesh;

/* ---- in the worker ------------------------------------------------------ */

/* Assimp's message, one line, printable, for our own message. */
static void clean_message(const char *in, char *out, size_t n)
{
    size_t k = 0;
    for (; in && *in && *in != '\n' && k + 1 < n; in++)
        out[k++] = (unsigned char)*in < 0x20 || (unsigned char)*in == 0x7f ? '?' : *in;
    out[k] = '\0';
}

static int put_mesh(sp_guard_buf *out, const struct aiMesh *m)
{
    wire_mesh w;
    memset(&w, 0, sizeof w);
    snprintf(w.name, sizeof w.name, "%.*s", (int)(m->mName.length < 63 ? m->mName.length : 63),
             m->mName.data);
    w.primitive_types = m->mPrimitiveTypes;
    w.material = (int32_t)m->mMaterialIndex;
    w.nverts = m->mNumVertices;
    w.nfaces = m->mNumFaces;
    for (unsigned f = 0; f < m->mNumFaces; f++)
        w.nindices += m->mFaces[f].mNumIndices;
    w.has_normals = m->mNormals != NULL;
    w.has_colors = m->mColors[0] != NULL;
    if (sp_guard_buf_put(out, &w, sizeof w))
        return -1;
    for (unsigned v = 0; v < m->mNumVertices; v++) {
        float p[3] = {m->mVertices[v].x, m->mVertices[v].y, m->mVertices[v].z};
        if (sp_guard_buf_put(out, p, sizeof p))
            return -1;
    }
    for (unsigned v = 0; w.has_normals && v < m->mNumVertices; v++) {
        float p[3] = {m->mNormals[v].x, m->mNormals[v].y, m->mNormals[v].z};
        if (sp_guard_buf_put(out, p, sizeof p))
            return -1;
    }
    for (unsigned v = 0; w.has_colors && v < m->mNumVertices; v++) {
        const struct aiColor4D *c = &m->mColors[0][v];
        float p[4] = {c->r, c->g, c->b, c->a};
        if (sp_guard_buf_put(out, p, sizeof p))
            return -1;
    }
    for (unsigned f = 0; f < m->mNumFaces; f++) {
        uint32_t k = m->mFaces[f].mNumIndices;
        if (sp_guard_buf_put(out, &k, sizeof k))
            return -1;
    }
    for (unsigned f = 0; f < m->mNumFaces; f++)
        if (m->mFaces[f].mNumIndices &&
            sp_guard_buf_put(out, m->mFaces[f].mIndices,
                             m->mFaces[f].mNumIndices * sizeof(uint32_t)))
            return -1;
    return 0;
}

/* The job: in = u32 flags, then the path (NUL-terminated). */
static int import_job(const void *in, size_t n, sp_guard_buf *out, char *msg, size_t msize)
{
    unsigned flags;
    if (n < sizeof flags + 1 || ((const char *)in)[n - 1] != '\0') {
        snprintf(msg, msize, "model import: malformed request");
        return 1;
    }
    memcpy(&flags, in, sizeof flags);
    const char *path = (const char *)in + sizeof flags;
    const struct aiScene *sc = aiImportFile(path, flags);
    if (!sc) {
        char why[512];
        clean_message(aiGetErrorString(), why, sizeof why);
        if (strstr(why, "mNumMeshes is 0"))
            snprintf(msg, msize, "%s: the file holds no meshes (nothing to show)", path);
        else
            snprintf(msg, msize, "%s: cannot read model: %s", path, why[0] ? why : "unknown");
        return 1;
    }
    uint32_t nm = sc->mNumMeshes;
    int bad = sp_guard_buf_put(out, &nm, sizeof nm);
    for (unsigned i = 0; i < nm && !bad; i++)
        bad = put_mesh(out, sc->mMeshes[i]);
    aiReleaseImport(sc);
    if (bad)
        snprintf(msg, msize, "%s: the model is too large to pass back (out of memory)", path);
    return bad;
}

/* ---- in the caller ------------------------------------------------------ */

typedef struct {
    const unsigned char *p;
    size_t left;
} cursor;

/* n items of `size` bytes from the answer, or NULL if fewer remain. */
static const void *take(cursor *c, uint64_t n, size_t size)
{
    if (size && n > c->left / size)
        return NULL;
    const void *p = c->p;
    c->p += n * size;
    c->left -= n * size;
    return p;
}

static void *copy_out(const void *src, size_t n, size_t size)
{
    void *d = malloc(n ? n * size : 1);
    if (d && n)
        memcpy(d, src, n * size);
    return d;
}

static sp_status bad_answer(sp_context *ctx, const char *path, const char *what)
{
    return sp_fail(ctx, SP_ERR_INTERNAL, "%s: the guarded model importer gave a malformed "
                   "answer (%s)", path, what);
}

/* Finite coordinates; non-finite normals and colours become 0 (Assimp
 * computes them for some formats and may divide by a zero length). */
static sp_status check_arrays(sp_context *ctx, const char *path, sp_import_mesh *m)
{
    for (int v = 0; v < m->nverts; v++)
        if (!isfinite(m->xyz[3 * v]) || !isfinite(m->xyz[3 * v + 1]) ||
            !isfinite(m->xyz[3 * v + 2]))
            return sp_fail(ctx, SP_ERR_INVALID,
                           "%s: vertex %d of mesh '%s' has a non-finite coordinate", path, v,
                           m->name);
    for (int k = 0; m->normals && k < 3 * m->nverts; k++)
        if (!isfinite(m->normals[k]))
            m->normals[k] = 0.0f;
    for (int k = 0; m->colors && k < 4 * m->nverts; k++)
        if (!isfinite(m->colors[k]))
            m->colors[k] = 0.0f;
    return SP_OK;
}

static sp_status read_faces(sp_context *ctx, const char *path, cursor *c, const wire_mesh *w,
                            sp_import_mesh *m)
{
    const uint32_t *counts = take(c, w->nfaces, sizeof *counts);
    if (!counts || w->nindices > (uint64_t)INT32_MAX)
        return bad_answer(ctx, path, "faces");
    m->face_count = malloc((w->nfaces ? w->nfaces : 1) * sizeof(int));
    m->face_start = malloc((w->nfaces ? w->nfaces : 1) * sizeof(int));
    if (!m->face_count || !m->face_start)
        return sp_fail(ctx, SP_ERR_NOMEM, "%s: out of memory for the faces", path);
    uint64_t at = 0;
    for (uint32_t f = 0; f < w->nfaces; f++) {
        if (counts[f] < 1 || at + counts[f] > w->nindices)
            return bad_answer(ctx, path, "face sizes");
        m->face_count[f] = (int)counts[f];
        m->face_start[f] = (int)at;
        at += counts[f];
    }
    const uint32_t *ix = take(c, w->nindices, sizeof *ix);
    if (!ix || at != w->nindices)
        return bad_answer(ctx, path, "indices");
    m->nfaces = (int)w->nfaces;
    m->nindices = (int)w->nindices;
    if (!(m->index = copy_out(ix, w->nindices, sizeof(int))))
        return sp_fail(ctx, SP_ERR_NOMEM, "%s: out of memory for the faces", path);
    for (int k = 0; k < m->nindices; k++)
        if ((unsigned)m->index[k] >= (unsigned)m->nverts)
            return sp_fail(ctx, SP_ERR_INVALID, "%s: a face of mesh '%s' refers to vertex %u "
                           "of %d", path, m->name, (unsigned)m->index[k], m->nverts);
    return SP_OK;
}

static sp_status read_mesh(sp_context *ctx, const char *path, cursor *c, sp_import_mesh *m)
{
    const wire_mesh *w = take(c, 1, sizeof *w);
    if (!w)
        return bad_answer(ctx, path, "mesh header");
    wire_mesh h;
    memcpy(&h, w, sizeof h);
    h.name[sizeof h.name - 1] = '\0';
    memcpy(m->name, h.name, sizeof m->name);
    m->primitive_types = h.primitive_types;
    m->material = h.material;
    if (h.nverts > (uint32_t)INT32_MAX || h.nfaces > (uint32_t)INT32_MAX)
        return bad_answer(ctx, path, "counts");
    m->nverts = (int)h.nverts;
    const float *xyz = take(c, 3ull * h.nverts, sizeof(float));
    const float *nrm = h.has_normals ? take(c, 3ull * h.nverts, sizeof(float)) : NULL;
    const float *rgba = h.has_colors ? take(c, 4ull * h.nverts, sizeof(float)) : NULL;
    if (!xyz || (h.has_normals && !nrm) || (h.has_colors && !rgba))
        return bad_answer(ctx, path, "vertices");
    m->xyz = copy_out(xyz, 3ull * h.nverts, sizeof(float));
    m->normals = nrm ? copy_out(nrm, 3ull * h.nverts, sizeof(float)) : NULL;
    m->colors = rgba ? copy_out(rgba, 4ull * h.nverts, sizeof(float)) : NULL;
    if (!m->xyz || (nrm && !m->normals) || (rgba && !m->colors))
        return sp_fail(ctx, SP_ERR_NOMEM, "%s: out of memory for the vertices", path);
    sp_status s = check_arrays(ctx, path, m);
    return s ? s : read_faces(ctx, path, c, &h, m);
}

static sp_status read_answer(sp_context *ctx, const char *path, const sp_guard_buf *b,
                             sp_import *out)
{
    cursor c = {b->data, b->len};
    const uint32_t *nm = take(&c, 1, sizeof *nm);
    if (!nm || *nm > (uint32_t)INT32_MAX || *nm > c.left / sizeof(wire_mesh))
        return bad_answer(ctx, path, "mesh count");
    out->meshes = calloc(*nm ? *nm : 1, sizeof *out->meshes);
    if (!out->meshes)
        return sp_fail(ctx, SP_ERR_NOMEM, "%s: out of memory", path);
    out->nmeshes = (int)*nm;
    for (int i = 0; i < out->nmeshes; i++) {
        sp_status s = read_mesh(ctx, path, &c, &out->meshes[i]);
        if (s)
            return s;
    }
    return c.left ? bad_answer(ctx, path, "trailing bytes") : SP_OK;
}

sp_status sp_model_import(sp_context *ctx, const char *path, unsigned ai_flags,
                          sp_import *out)
{
    memset(out, 0, sizeof *out);
    sp_status s = sp_model_precheck(ctx, path);
    if (s)
        return s;
    size_t plen = strlen(path);
    unsigned flags = ai_flags | aiProcess_ValidateDataStructure | aiProcess_PreTransformVertices;
    unsigned char *req = malloc(sizeof flags + plen + 1);
    if (!req)
        return sp_fail(ctx, SP_ERR_NOMEM, "%s: out of memory", path);
    memcpy(req, &flags, sizeof flags);
    memcpy(req + sizeof flags, path, plen + 1);
    sp_guard_spec spec = {"the model importer (Assimp)", path,
                          sp_limit(&ctx->limits, &ctx->limits.model_cpu_s),
                          sp_limit(&ctx->limits, &ctx->limits.model_memory_mb),
                          "model_cpu_s", "model_memory_mb", 0};
    sp_guard_buf answer = {NULL, 0, 0, (size_t)(spec.memory_mb * 1048576.0)};
    s = sp_guard_call(ctx, &spec, import_job, req, sizeof flags + plen + 1, &answer);
    free(req);
    if (!s)
        s = read_answer(ctx, path, &answer, out);
    sp_guard_buf_free(&answer);
    if (s)
        sp_import_free(out);
    return s;
}

void sp_import_free(sp_import *m)
{
    if (!m)
        return;
    for (int i = 0; m->meshes && i < m->nmeshes; i++) {
        sp_import_mesh *e = &m->meshes[i];
        free(e->xyz);
        free(e->normals);
        free(e->colors);
        free(e->face_count);
        free(e->face_start);
        free(e->index);
    }
    free(m->meshes);
    m->meshes = NULL;
    m->nmeshes = 0;
}
