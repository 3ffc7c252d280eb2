/*
 * encode.h -- (interface being written; see README).
 */
#ifndef SCANPLANE_ENCODE_H
#define SCANPLANE_ENCODE_H

#include "../scanplane.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifdef __cplusplus
}
#endif
#endif
