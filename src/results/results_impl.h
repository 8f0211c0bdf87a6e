/* Private to the results module: what the tables and the plots of the
 * critical wind curves (Fig. 13) both need. */
#ifndef WVBI_RESULTS_IMPL_H
#define WVBI_RESULTS_IMPL_H

#include "wvbi/results.h"

/* 1 when convoy group g has a critical speed for the ratio of panel q (0, 1,
 * 2: accident, comfort at the centroid, at the driver's seat) at one of the
 * set's wind speeds at least (first n records): its curve has a point. */
int wvbi_results_cwc_has_point(const wvbi_results_set *rs, size_t g, int q, size_t n);

#endif
