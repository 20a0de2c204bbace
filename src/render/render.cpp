#include "render/render.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "core/number_list.h"
#include "io/path_util.h"

namespace tinopt {

Window tin_window(const Tin& tin, double margin) {
  if (tin.vertices.empty()) throw Error("cannot draw a TIN without vertices");
  Window w{tin.vertices[0].x, tin.vertices[0].y, tin.vertices[0].x, tin.vertices[0].y};
  for (const Vec3& v : tin.vertices) {
    w.xmin = std::min(w.xmin, v.x), w.xmax = std::max(w.xmax, v.x);
    w.ymin = std::min(w.ymin, v.y), w.ymax = std::max(w.ymax, v.y);
  }
  double side = std::max(w.width(), w.height());
  if (!(side > 0)) side = 1;
  // A thin TIN (all vertices on a line) still gets a window with area.
  const double pad_x = margin * side + (w.width() > 0 ? 0 : side / 2);
  const double pad_y = margin * side + (w.height() > 0 ? 0 : side / 2);
  return {w.xmin - pad_x, w.ymin - pad_y, w.xmax + pad_x, w.ymax + pad_y};
}

Window parse_window(const std::string& text) {
  const std::vector<double> v = parse_number_list(text, "--window", 4, "xmin,ymin,xmax,ymax");
  const Window w{v[0], v[1], v[2], v[3]};
  if (w.empty()) throw Error("--window '" + text + "': needs xmin < xmax and ymin < ymax");
  return w;
}

ImageSize image_size(const Window& window, int size_px) {
  if (window.empty()) throw Error("image size: the window has no area");
  const int n = std::max(1, size_px);
  const double w = window.width(), h = window.height();
  if (w >= h) return {n, std::max(1, static_cast<int>(std::lround(n * h / w)))};
  return {std::max(1, static_cast<int>(std::lround(n * w / h))), n};
}

ImageFormat image_format_from_path(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (const ImageFormatInfo* f = ext.empty() ? nullptr : kImageFormats.find(ext.substr(1))) return f->value;
  throw Error(path + ": unknown image format '" + ext + "' (use " + join(kImageFormats.names(".")) + ")");
}

}  // namespace tinopt
