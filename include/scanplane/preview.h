/*
 * preview.h -- (interface being written; see README).
 */
#ifndef SCANPLANE_PREVIEW_H
#define SCANPLANE_PREVIEW_H

#include "../scanplane.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifdef __cplusplus
}
#endif
#endif
