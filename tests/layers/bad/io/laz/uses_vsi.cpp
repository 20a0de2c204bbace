// Planted violation: the LAZ decoder is plain C++, without GDAL.
#include <cpl_vsi.h>
