// LandXML 1.2 TIN surfaces (.xml): the reader and writer behind read_tin / write_tin, and what the reader
// saw that a Tin cannot hold.
//
// Conventions: a <P> holds "northing easting elevation" (y x z); ids are written from 1 and may be any
// distinct integers on reading; faces are written counter-clockwise in XY, and a file wound clockwise is
// reversed on reading. The CRS goes to <CoordinateSystem ogcWktCode="WKT"> (plus epsgCode when it has one)
// and comes back from ogcWktCode, else from epsgCode (as WKT when PROJ knows the code, else "EPSG:n").
#pragma once
#include <cstddef>
#include <string>
#include <string_view>

#include "core/constraints.h"
#include "core/tin.h"

namespace tinopt {

class InputBuffer;
class OutputBuffer;

struct LandXmlInfo {
  std::string surface_name;          // of the surface read
  std::string linear_unit;           // from <Metric>/<Imperial>, e.g. "meter", "USSurveyFoot"; empty if absent
  std::size_t surfaces = 0;          // <Surface> elements seen up to the one read
  std::size_t skipped_surfaces = 0;  // non-TIN (grid) surfaces passed over
  std::size_t invisible_faces = 0;   // faces with i="1", dropped
  std::size_t unused_points = 0;     // points no visible face uses, dropped
  bool reversed = false;             // the faces were clockwise and have been reversed
};

// Reads the first <Surface> whose TIN <Definition> has points; fills vertices, triangles and crs
// (neighbours are the caller's). Errors name the file and line.
void read_landxml(InputBuffer& in, Tin& tin, LandXmlInfo* info = nullptr);

// Writes a whole LandXML document with one surface. Date and time are UTC now, or SOURCE_DATE_EPOCH.
// Metric units, unless the CRS's linear unit is the international or US survey foot (then Imperial).
// With `source`, the surface starts with <SourceData> (LandXML 1.2): <Boundaries> holds each boundary loop of
// the TIN as a <Boundary bndType="outer"> (counter-clockwise) or "void" (a hole) with edgeTrim="true", and
// <Breaklines> each breakline as a <Breakline brkType="standard">, both as closed or open <PntList3D> of
// "northing easting elevation". The reader skips them: the faces are the surface.
void write_landxml(const Tin& tin, OutputBuffer& out, std::string_view surface_name, const SourceLines& source = {});

}  // namespace tinopt
