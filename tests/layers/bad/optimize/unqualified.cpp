// Planted violation: an include that does not name its folder, and OGR in the optimiser.
#include "swap.h"
#include <ogrsf_frmts.h>
