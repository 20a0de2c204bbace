// Planted violation: the core layer may not include GDAL.
#include <gdal_priv.h>
