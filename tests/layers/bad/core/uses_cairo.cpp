// Planted violation: the core layer may not include Cairo, nor a higher layer.
#include <cairo.h>
#include "io/tin_io.h"
