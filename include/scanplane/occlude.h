/*
 * occlude.h -- (interface being written; see README).
 */
#ifndef SCANPLANE_OCCLUDE_H
#define SCANPLANE_OCCLUDE_H

#include "../scanplane.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifdef __cplusplus
}
#endif
#endif
