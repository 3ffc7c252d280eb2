/*
 * view.h -- (interface being written; see README).
 */
#ifndef SCANPLANE_VIEW_H
#define SCANPLANE_VIEW_H

#include "../scanplane.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifdef __cplusplus
}
#endif
#endif
