/* Private to the assess module and its tests. */
#ifndef WVBI_ASSESS_IMPL_H
#define WVBI_ASSESS_IMPL_H

#include "wvbi/assess.h"

/* Appends one step of modal accelerations qdd[n_modes] to the deck record
 * (what the observer does after each engine step); a full record is left as it is. */
void wvbi_assess_deck_record(wvbi_assess *a, const double *qdd);

#endif
