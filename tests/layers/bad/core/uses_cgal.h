// Planted violation: CGAL in core outside predicates.cpp.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
