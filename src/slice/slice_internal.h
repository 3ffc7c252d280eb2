/*
 * slice_internal.h -- helpers shared by the slice stage's files (not part
 * of the public interface).
 */
#ifndef SP_SLICE_INTERNAL_H
#define SP_SLICE_INTERNAL_H

#include "scanplane.h"

/* Scanplanes j0..j1 whose y_j lies in [y_lo - eps, y_hi + eps]; j0 > j1
 * when none. */
void sp_slice_plane_range(const sp_display *d, double y_lo, double y_hi,
                          double eps, int *j0, int *j1);

/* The scanplane nearest to y, or -1 when y is more than half a spacing
 * beyond the outer scanplanes. */
int sp_slice_nearest_plane(const sp_display *d, double y);

/* Checks a mesh's indices and counts; names the mesh on failure. */
sp_status sp_slice_check_mesh(sp_context *ctx, const sp_mesh *m, int mesh_index);

/* Backface culling: (*culled)[p] = 1 when polygon p's front is visible
 * from no point of the hologram line (horizontal rays in the polygon's own
 * scanplane: n . (h - q) <= 0 for every vertex q and both hologram ends h).
 * *culled is malloc'd, freed by the caller. */
sp_status sp_slice_backfaces(const sp_display *d, const sp_mesh *m,
                             unsigned char **culled);

#endif
