// The self-contained report page of `tinopt run`: the pictures (embedded PNG) and the paper's tables.
#pragma once
#include <string>

#include <nlohmann/json.hpp>

namespace tinopt {

// PNG bytes of each picture; an empty one is left out of the page.
struct ReportImages {
  std::string wire_delaunay, wire_optimized;          // Figure 7: wireframe over hillshade
  std::string inset_delaunay, inset_optimized;        // the same, zoomed on the area that changed most
  std::string contours_delaunay, contours_optimized;  // Figure 8: height curves
  std::string difference;                             // |z_opt - z_del|
  std::string histogram;                              // dihedral angles before / after
};

// `report` is report.json's content (docs/report.md lists its fields); missing fields show as "-".
std::string report_html(const nlohmann::json& report, const ReportImages& images);

}  // namespace tinopt
