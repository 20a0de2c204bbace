#include "report/report_html.h"

#include <cmath>
#include <cstdio>

#include "optimize/optimize.h"
#include "report/base64.h"

namespace tinopt {
namespace {

using nlohmann::json;

std::string escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// The value at a JSON pointer ("/optimize/levels"), or null.
const json& at(const json& j, const char* pointer) {
  static const json null;
  const json::json_pointer p(pointer);
  return j.contains(p) ? j.at(p) : null;
}

std::string num(const json& v, const char* format = "%.6g") {
  if (!v.is_number()) return v.is_string() ? escape(v.get<std::string>()) : "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v.get<double>());
  return buf;
}

std::string count(const json& v) {
  if (!v.is_number()) return "-";
  // Thin spaces between thousands, as in the paper's tables.
  std::string digits = std::to_string(v.get<long long>()), out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0 && digits[i - 1] != '-') out += "&#8201;";
    out += digits[i];
  }
  return out;
}

std::string percent_change(const json& before, const json& after) {
  if (!before.is_number() || !after.is_number() || before.get<double>() == 0) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%+.1f %%", 100 * (after.get<double>() / before.get<double>() - 1));
  return buf;
}

std::string strategy_words(const json& s) {
  if (!s.is_string()) return num(s);
  const auto* row = kStrategies.find(s.get<std::string>());
  return row && *row->words ? row->words : num(s);
}

std::string image(const std::string& png, const std::string& alt) {
  if (png.empty()) return "";
  return "<img alt=\"" + escape(alt) + "\" src=\"data:image/png;base64," + base64_encode(png) + "\">";
}

std::string figure_pair(const std::string& left, const std::string& right, const std::string& left_caption,
                        const std::string& right_caption) {
  if (left.empty() && right.empty()) return "";
  return "<div class=\"pair\"><figure>" + image(left, left_caption) + "<figcaption>" + left_caption +
         "</figcaption></figure><figure>" + image(right, right_caption) + "<figcaption>" + right_caption +
         "</figcaption></figure></div>\n";
}

std::string row(std::initializer_list<std::string> cells, bool header = false) {
  std::string s = "<tr>";
  for (const std::string& c : cells) s += (header ? "<th>" : "<td>") + c + (header ? "</th>" : "</td>");
  return s + "</tr>\n";
}

std::string energy_table(const json& r) {
  const json& b = at(r, "/optimize/energies/before");
  const json& a = at(r, "/optimize/energies/after");
  const std::string g = num(at(r, "/optimize/gamma"), "%g");
  std::string s = "<table>\n" + row({"energy", "Delaunay", "optimised", "change"}, true);
  const std::pair<const char*, std::string> rows[] = {
      {"Fc_g1", "F<sup>c</sup>, &gamma; = 1"}, {"Fc", "F<sup>c</sup>, &gamma; = " + g},
      {"Fa_g1", "F<sup>&alpha;</sup>, &gamma; = 1"}, {"Fa", "F<sup>&alpha;</sup>, &gamma; = " + g}};
  for (const auto& [key, label] : rows) {
    const json& vb = b.is_object() && b.contains(key) ? b[key] : json();
    const json& va = a.is_object() && a.contains(key) ? a[key] : json();
    s += row({label, num(vb), num(va), percent_change(vb, va)});
  }
  return s + "</table>\n";
}

// How annealing started: one chain's start as its pilot chose it, or the best of several chains, or greedy
// descent where it ended below them all.
std::string start_cell(const json& r) {
  const json& pilot = at(r, "/optimize/pilot/start");
  if (pilot.is_string()) return escape(pilot.get<std::string>()) + " (pilot)";
  if (at(r, "/optimize/greedy_candidate/kept") == true) return "greedy (lowest F)";
  const json& chains = at(r, "/optimize/chains");
  if (at(r, "/optimize/strategy") == "anneal" && chains.is_number() && chains.get<int>() > 1)
    return "best of " + count(chains) + " chains";
  return "-";
}

std::string run_table(const json& r) {
  std::string s = "<table>\n" + row({"faces", "strategy", "start", "levels", "attempts", "swaps", "seconds"}, true);
  s += row({count(at(r, "/optimize/faces")), num(at(r, "/optimize/strategy")), start_cell(r),
            count(at(r, "/optimize/levels")), count(at(r, "/optimize/attempts")), count(at(r, "/optimize/swaps")),
            num(at(r, "/optimize/seconds"), "%.2f")});
  return s + "</table>\n";
}

std::string contour_table(const json& r) {
  std::string s = "<table>\n" + row({"", "levels", "lines", "closed", "vertices", "total length"}, true);
  for (const char* which : {"delaunay", "optimized"}) {
    const std::string base = std::string("/contours/") + which;
    s += row({which == std::string("delaunay") ? "Delaunay" : "optimised", count(at(r, "/contours/levels")),
              count(at(r, (base + "/features").c_str())), count(at(r, (base + "/closed").c_str())),
              count(at(r, (base + "/vertices").c_str())), num(at(r, (base + "/total_length").c_str()), "%.1f")});
  }
  return s + "</table>\n";
}

std::string timing_table(const json& r) {
  const json& t = at(r, "/timings");
  if (!t.is_object()) return "";
  std::string s = "<table>\n" + row({"stage", "seconds", "share"}, true);
  const double total = t.contains("total") && t["total"].is_number() ? t["total"].get<double>() : 0;
  for (const auto& [stage, seconds] : t.items()) {
    if (stage == "total" || !seconds.is_number()) continue;
    char share[32] = "-";
    if (total > 0) std::snprintf(share, sizeof share, "%.0f %%", 100 * seconds.get<double>() / total);
    s += row({escape(stage), num(seconds, "%.2f"), share});
  }
  s += row({"<b>total</b>", num(t.value("total", json()), "%.2f"), ""});
  return s + "</table>\n";
}

std::string input_summary(const json& r) {
  std::string s = "<table>\n";
  for (const json& f : at(r, "/input/files").is_array() ? at(r, "/input/files") : json::array()) {
    std::string dropped;
    if (f.contains("dropped"))
      for (const auto& [why, n] : f["dropped"].items()) dropped += (dropped.empty() ? "" : ", ") + count(n) + " " + escape(why);
    s += row({escape(f.value("path", "")), escape(f.value("format", "")), count(f.value("points", json())) + " points" +
                                                                            (dropped.empty() ? "" : " (dropped: " + dropped + ")")});
  }
  s += row({"duplicates merged", count(at(r, "/input/duplicates_merged")), ""});
  s += row({"CRS", num(at(r, "/input/crs_name")), num(at(r, "/input/frame"))});
  return s + "</table>\n";
}

}  // namespace

std::string report_html(const json& r, const ReportImages& im) {
  std::string h;
  h += "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>tinopt report</title>\n<style>\n"
       "body{font-family:system-ui,sans-serif;margin:2em auto;max-width:1400px;padding:0 1em;color:#222}\n"
       "h1{font-size:1.6em}h2{font-size:1.2em;margin-top:2em;border-bottom:1px solid #ccc}\n"
       ".pair{display:flex;gap:1em;flex-wrap:wrap}.pair figure{flex:1 1 45%;margin:0}\n"
       "img{max-width:100%;border:1px solid #ddd}figcaption{font-size:.9em;color:#555;margin:.3em 0 1em}\n"
       "table{border-collapse:collapse;margin:.5em 0}td,th{border:1px solid #ccc;padding:.25em .7em;text-align:right}\n"
       "td:first-child,th:first-child{text-align:left}th{background:#f4f4f4}p.note{color:#555;max-width:60em}\n"
       "</style></head><body>\n";
  h += "<h1>tinopt: Delaunay and optimised TIN</h1>\n";
  h += "<p class=\"note\">The optimised TIN has the same points and boundary as the Delaunay TIN; only the edges "
       "differ. Edges were swapped to minimise F<sup>" + num(at(r, "/optimize/energy")) +
       "</sup> with &gamma; = " + num(at(r, "/optimize/gamma"), "%g") + " by " + strategy_words(at(r, "/optimize/strategy")) +
       ", so that they follow creases (road edges, embankments, ridges) instead of cutting across them.</p>\n";
  h += "<h2>Input</h2>\n" + input_summary(r);
  h += "<h2>TINs over a hillshade (Figure 7)</h2>\n";
  if (r.contains("constraints"))
    h += "<p class=\"note\">Breaklines are drawn in blue, the boundary of the TIN in purple, on every map.</p>\n";
  h += figure_pair(im.wire_delaunay, im.wire_optimized, "Delaunay", "optimised");
  h += figure_pair(im.inset_delaunay, im.inset_optimized, "Delaunay, zoomed on the area that changed most",
                   "optimised, the same area");
  h += "<h2>Height curves (Figure 8)</h2>\n";
  h += "<p class=\"note\">Interval " + num(at(r, "/contours/interval"), "%g") +
       ". Curves of the Delaunay TIN zig-zag where its edges cut a crease; those of the optimised TIN run straight "
       "along it.</p>\n";
  h += figure_pair(im.contours_delaunay, im.contours_optimized, "Delaunay", "optimised");
  h += contour_table(r);
  h += "<h2>Where the surfaces differ</h2>\n";
  h += "<p class=\"note\">|z<sub>optimised</sub> &minus; z<sub>Delaunay</sub>|: max " +
       num(at(r, "/difference/max_abs"), "%.4g") + ", RMS " + num(at(r, "/difference/rms"), "%.4g") +
       " (sampled on a grid of spacing " + num(at(r, "/difference/grid_spacing"), "%.4g") + ").</p>\n";
  if (!im.difference.empty()) h += "<figure>" + image(im.difference, "difference") + "</figure>\n";
  h += "<h2>Dihedral angles</h2>\n";
  if (!im.histogram.empty()) h += "<figure>" + image(im.histogram, "dihedral angle histogram") + "</figure>\n";
  h += "<h2>Energies (Table 1)</h2>\n" + energy_table(r);
  h += "<h2>Optimisation (Table 2)</h2>\n" + run_table(r);
  h += "<h2>Timings</h2>\n" + timing_table(r);
  if (at(r, "/peak_memory_bytes").is_number())
    h += "<p>Peak memory " + num(json(at(r, "/peak_memory_bytes").get<double>() / 1048576.0), "%.0f") + " MiB.</p>\n";
  h += "<p class=\"note\">tinopt " + num(at(r, "/tinopt_version")) + "; the numbers are in report.json.</p>\n";
  h += "</body></html>\n";
  return h;
}

}  // namespace tinopt
