/*
 * model_import.h -- THE way to read a model file: Assimp behind the guard.
 *
 * sp_model_import checks the file's bytes (model_check.c: empty files, NUL
 * bytes and invalid UTF-8 in text formats, PLY/OFF/STL header counts
 * against the file size), then runs Assimp's import with
 * aiProcess_ValidateDataStructure in a guarded child process (core/guard.h)
 * under the limits model_cpu_s and model_memory_mb, and brings back plain
 * arrays.  No Assimp type or pointer ever reaches the caller, and Assimp is
 * never called in the caller's process.  Every new way of loading a model
 * (point clouds, other post-processing) goes through this function: pass
 * the aiProcess_* flags you need, read the arrays you need.
 */
#ifndef SP_SCENE_MODEL_IMPORT_H
#define SP_SCENE_MODEL_IMPORT_H

#include "scanplane.h"

/* One mesh of the file, node transforms applied (aiProcess_PreTransformVertices
 * is always added), as Assimp left it after the requested post-processing. */
typedef struct sp_import_mesh {
    char name[64];             /* the mesh's name ("" if none), cut to 63 bytes  */
    unsigned primitive_types;  /* aiPrimitiveType bits (POINT 1, LINE 2,
                                  TRIANGLE 4, POLYGON 8)                       */
    int material;              /* Assimp's material index                       */
    int nverts;
    float *xyz;                /* 3 * nverts coordinates, all finite (checked)  */
    float *normals;            /* 3 * nverts, or NULL when the file has none    */
    float *colors;             /* 4 * nverts RGBA of the first colour set, or NULL */
    int nfaces;
    int *face_count;           /* nfaces index counts (>= 1)                    */
    int *face_start;           /* nfaces offsets into index                     */
    int nindices;
    int *index;                /* nindices vertex indices, each < nverts (checked) */
} sp_import_mesh;

typedef struct sp_import {
    int nmeshes;
    sp_import_mesh *meshes;
} sp_import;

/*
 * Import `path` with Assimp post-processing `ai_flags` (aiProcess_* bits;
 * aiProcess_ValidateDataStructure and aiProcess_PreTransformVertices are
 * always added).  *out is allocated by the call (free with
 * sp_import_free, also safe after a failure).  Errors name the file:
 * unreadable or malformed bytes (with the line where known), Assimp's own
 * message, or a crash / CPU / memory limit in the guarded importer.
 */
sp_status sp_model_import(sp_context *ctx, const char *path, unsigned ai_flags,
                          sp_import *out);
void sp_import_free(sp_import *m);

/*
 * The checks sp_model_import makes before Assimp sees the file (exposed for
 * tests and fuzzers): the format is taken from the file's first bytes, or
 * its extension where it has no signature.
 */
sp_status sp_model_precheck(sp_context *ctx, const char *path);

#endif
