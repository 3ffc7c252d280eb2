/*
 * preview.h -- scene (one animation frame) -> an ordinary 2-D image seen
 * from the centre of the view zone, to compose scenes without computing a
 * hologram (seed section 4.2.2).
 *
 * Camera: a pinhole at the eye E = (0, 0, D), D = display viewer_distance_mm,
 * looking toward -z, y up.  A point p at view depth w = D - p.z > 0
 * projects to pixel coordinates
 *     u = W/2 + f p.x / w,   v = H/2 - f p.y / w     (v grows downward)
 * with f = zoom * D * min(W / (1.25 w_h), H / (1.25 h_h)) pixels, w_h and
 * h_h the hologram's width (samples * pitch) and height (scanplanes *
 * spacing): at zoom 1 the hologram rectangle fills 80% of the image.
 * Pixel (i, j) covers [i, i+1) x [j, j+1) and is sampled at its centre
 * (i + 0.5, j + 0.5); triangle edges follow the top-left fill rule, so
 * abutting polygons cover every pixel exactly once.
 *
 * Shading: seed eq. 2.1 per pixel,
 *     I = k_a I_a + sum_lights I_l [k_d max(0, N.L) + k_s max(0, R.V)^n],
 * R = 2 (N.L) N - L, V toward the eye, two-sided (N is flipped toward the
 * viewer, as the seed draws back faces too).  Ambient and diffuse are
 * tinted by the material colour, specular is white.  N is the polygon
 * normal (flat) or the perspective-correct interpolation of the vertex
 * normals (smooth).  Surfaces outside the scanplane slab |y| <= h_h / 2
 * (which no scanplane images) are drawn dimmed and reddened.  The usable
 * volume is drawn in green: the hologram rectangle at z = 0 and the same
 * rectangle volume_depth_mm behind it, joined at the corners.
 */
#ifndef SCANPLANE_PREVIEW_H
#define SCANPLANE_PREVIEW_H

#include "../scanplane.h"

SP_BEGIN_DECLS

typedef struct sp_preview_camera {
    int width, height;
    double eye_z;    /* D, mm                      */
    double focal_px; /* f                          */
} sp_preview_camera;

/* The camera of the formula above for display d and view options v. */
void sp_preview_camera_make(const sp_display *d, const sp_scene_view *v,
                            sp_preview_camera *cam);
/* Project p; returns 0 (u, v untouched) when p is not in front of the eye. */
int sp_preview_project(const sp_preview_camera *cam, sp_vec3 p, double *u,
                       double *v);

/*
 * Render frame `frame` of sc with options v (NULL: sc->view) into
 * rgb[3 * (row * width + col)], row 0 at the top (caller allocates
 * 3 * width * height bytes).  Optional outputs (NULL to skip), each
 * width * height, caller-allocated:
 *   object[i]: index of the object seen at pixel i, -1 for background;
 *   depth[i]:  view depth w (mm) of that surface, INFINITY for background.
 * Deterministic and single-threaded.
 */
sp_status sp_preview_render(sp_context *ctx, const sp_scene *sc,
                            const sp_scene_view *v, int frame,
                            unsigned char *rgb, int *object, float *depth);

/* Render and write an 8-bit RGB PNG atomically (nothing is left at path
 * on failure). */
sp_status sp_preview_write_png(sp_context *ctx, const sp_scene *sc,
                               const sp_scene_view *v, int frame,
                               const char *path);

SP_END_DECLS
#endif
