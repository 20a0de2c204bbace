// LandXML 1.2 TIN surfaces (.xml).
//
// Write: one <Surface> with <Definition surfType="TIN">: points as "northing easting elevation" (y x z, the
// LandXML order) with ids from 1, faces as the TIN's counter-clockwise corners; the CRS as ogcWktCode (and
// epsgCode when it has one); Metric or Imperial units from the CRS's linear unit.
// Read: a streaming scanner, not a validating XML parser. It takes the first <Surface> whose <Definition>
// holds <Pnts>, ignores namespace prefixes, skips comments, processing instructions and DOCTYPE, and drops
// faces marked invisible (i="1") and the points no visible face uses.

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <map>
#include <set>
#include <unordered_map>
#include <vector>

#include "crs/crs.h"
#include "core/error.h"
#include "io/output_time.h"
#include "crs/gdal_util.h"
#include "io/landxml.h"
#include "io/tin_formats.h"

#ifndef TINOPT_VERSION
#define TINOPT_VERSION "dev"
#endif

namespace tinopt {

namespace {

// ---- CRS helpers ----

struct CrsFacts {
  double metres_per_unit = 1;  // of the horizontal axes
  std::string epsg;            // empty when the CRS has no EPSG code of its own
};

// A CRS GDAL cannot parse is still written (as the WKT it is), with metric units and no code.
CrsFacts crs_facts(const std::string& wkt) {
  CrsFacts facts;
  if (wkt.empty()) return facts;
  try {
    facts.metres_per_unit = crs_linear_unit_metres(wkt);
  } catch (const Error&) {
  }
  facts.epsg = crs_epsg_code(wkt);
  return facts;
}

std::string wkt_from_epsg(const std::string& code) {
  if (code.empty() || code.find_first_not_of("0123456789") != std::string::npos) return "EPSG:" + code;
  try {
    return crs_from_user_input("EPSG:" + code);
  } catch (const Error&) {
    return "EPSG:" + code;  // unknown to this PROJ database: keep the code, it still says what was meant
  }
}

// ---- writing ----

void put_escaped(OutputBuffer& out, std::string_view s) {
  for (char c : s) switch (c) {
      case '&': out.put("&amp;"); break;
      case '<': out.put("&lt;"); break;
      case '>': out.put("&gt;"); break;
      case '"': out.put("&quot;"); break;
      case '\n': out.put("&#10;"); break;  // a parser turns raw line ends in attributes into spaces
      case '\r': out.put("&#13;"); break;
      case '\t': out.put("&#9;"); break;
      default: out.put(c);
    }
}

// LandXML's required date and time attributes, from output_time(): the same TIN gives the same bytes.
std::string timestamp(const char* format) { return output_time_text(format); }

// ---- reading ----

// Ceiling: one tag, or the text of one element, at most 1 MiB (a <P> holds < 100 bytes, a WKT a few KiB), so
// an unterminated tag or a giant element fails instead of growing a string as large as the file.
constexpr std::size_t kMaxMarkup = std::size_t{1} << 20;

[[noreturn]] void markup_too_long(const InputBuffer& in, const char* what) {
  in.fail_line(std::string(what) + " longer than " + std::to_string(kMaxMarkup) + " bytes");
}

// The input as one stream of characters, line ends read as blanks (XML treats them as white space in
// everything this reader keeps), with the line number for messages.
class Chars {
 public:
  explicit Chars(InputBuffer& in) : in_(in) {}

  bool get(char& c) {
    if (pos_ < line_.size()) {
      c = line_[pos_++];
      return true;
    }
    if (!in_.next_line(line_)) return false;
    pos_ = 0;
    c = ' ';
    return true;
  }

  // Consumes the characters before the next '<' and the '<' itself, appending them to *text when given;
  // false at the end of the input.
  bool to_markup(std::string* text) {
    for (;;) {
      const char* begin = line_.data() + pos_;
      const std::size_t n = line_.size() - pos_;
      if (const void* lt = n ? std::memchr(begin, '<', n) : nullptr) {
        const std::size_t k = static_cast<std::size_t>(static_cast<const char*>(lt) - begin);
        if (text) text->append(begin, k);
        pos_ += k + 1;
        if (text && text->size() > kMaxMarkup) markup_too_long(in_, "XML element text");
        return true;
      }
      if (text) text->append(begin, n).push_back(' ');
      if (text && text->size() > kMaxMarkup) markup_too_long(in_, "XML element text");
      if (!in_.next_line(line_)) return false;
      pos_ = 0;
    }
  }

  // Consumes everything up to and including `end` (which holds no line end), appending the characters
  // before it to *text when given; false at the end of the input.
  bool past(std::string_view end, std::string* text = nullptr) {
    for (;;) {
      const std::string_view rest = line_.substr(pos_);
      if (const std::size_t at = rest.find(end); at != std::string_view::npos) {
        if (text) text->append(rest.substr(0, at));
        pos_ += at + end.size();
        if (text && text->size() > kMaxMarkup) markup_too_long(in_, "XML CDATA section");
        return true;
      }
      if (text) text->append(rest).push_back(' ');
      if (text && text->size() > kMaxMarkup) markup_too_long(in_, "XML CDATA section");
      if (!in_.next_line(line_)) return false;
      pos_ = 0;
    }
  }

  std::uint64_t line() const { return in_.line(); }

 private:
  InputBuffer& in_;
  std::string_view line_;
  std::size_t pos_ = 0;
};

enum class Markup { Start, End, Empty, Other };  // Empty: a self-closing <tag/>

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

// The name without its namespace prefix.
std::string_view local_name(std::string_view name) {
  const std::size_t colon = name.rfind(':');
  return colon == std::string_view::npos ? name : name.substr(colon + 1);
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  return true;
}

// XML character and entity references in an attribute value.
std::string unescape(std::string_view s, const InputBuffer& in, std::uint64_t line) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '&') {
      out += s[i];
      continue;
    }
    const std::size_t semi = s.find(';', i);
    if (semi == std::string_view::npos) in.fail_line(line, "bad XML entity in " + quote(s.substr(i)));
    const std::string_view ref = s.substr(i + 1, semi - i - 1);
    if (ref == "amp") out += '&';
    else if (ref == "lt") out += '<';
    else if (ref == "gt") out += '>';
    else if (ref == "quot") out += '"';
    else if (ref == "apos") out += '\'';
    else if (ref.size() > 1 && ref[0] == '#') {
      const bool hex = ref[1] == 'x' || ref[1] == 'X';
      const std::string digits(ref.substr(hex ? 2 : 1));
      char* end = nullptr;
      const unsigned long code = std::strtoul(digits.c_str(), &end, hex ? 16 : 10);
      if (digits.empty() || *end != '\0' || code == 0 || code > 0x10FFFF)
        in.fail_line(line, "bad XML character reference " + quote(s.substr(i, semi - i + 1)));
      if (code < 0x80) {  // UTF-8
        out += static_cast<char>(code);
      } else if (code < 0x800) {
        out += static_cast<char>(0xC0 | (code >> 6));
        out += static_cast<char>(0x80 | (code & 0x3F));
      } else if (code < 0x10000) {
        out += static_cast<char>(0xE0 | (code >> 12));
        out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
        out += static_cast<char>(0x80 | (code & 0x3F));
      } else {
        out += static_cast<char>(0xF0 | (code >> 18));
        out += static_cast<char>(0x80 | ((code >> 12) & 0x3F));
        out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
        out += static_cast<char>(0x80 | (code & 0x3F));
      }
    } else {
      in.fail_line(line, "unknown XML entity " + quote(s.substr(i, semi - i + 1)));
    }
    i = semi;
  }
  return out;
}

// One start or empty tag's text after '<', as read: "name a=\"1\" b='x'" (without the closing '/').
struct Tag {
  std::string text;
  std::string_view name() const {
    std::size_t n = 0;
    while (n < text.size() && !is_space(text[n])) ++n;
    return local_name(std::string_view(text).substr(0, n));
  }
  // The value of attribute `key` (local name), unescaped; false when absent.
  bool attr(std::string_view key, std::string& value, const InputBuffer& in, std::uint64_t line) const {
    const std::string_view s = text;
    std::size_t i = 0;
    while (i < s.size() && !is_space(s[i])) ++i;  // the element name
    for (;;) {
      while (i < s.size() && is_space(s[i])) ++i;
      if (i >= s.size()) return false;
      const std::size_t name_begin = i;
      while (i < s.size() && s[i] != '=' && !is_space(s[i])) ++i;
      const std::string_view name = local_name(s.substr(name_begin, i - name_begin));
      while (i < s.size() && is_space(s[i])) ++i;
      if (i >= s.size() || s[i] != '=') in.fail_line(line, "bad XML attribute in <" + quote(s) + ">");
      ++i;
      while (i < s.size() && is_space(s[i])) ++i;
      if (i >= s.size() || (s[i] != '"' && s[i] != '\''))
        in.fail_line(line, "XML attribute value without quotes in <" + quote(s) + ">");
      const char q = s[i++];
      const std::size_t end = s.find(q, i);
      if (end == std::string_view::npos) in.fail_line(line, "unterminated XML attribute in <" + quote(s) + ">");
      if (name == key) {
        value = unescape(s.substr(i, end - i), in, line);
        return true;
      }
      i = end + 1;
    }
  }
};

// Reads the markup after a '<': the kind, and for tags the text (start/empty) or the name (end).
Markup read_markup(Chars& chars, const InputBuffer& in, Tag& tag, std::string& text) {
  const std::uint64_t line = chars.line();
  auto eof = [&](const char* what) { in.fail_line(line, std::string("unexpected end of file in ") + what); };
  char c;
  if (!chars.get(c)) eof("markup");
  tag.text.clear();
  if (c == '?') {
    if (!chars.past("?>")) eof("a processing instruction");
    return Markup::Other;
  }
  if (c == '!') {
    std::string head;
    for (int k = 0; k < 2 && chars.get(c); ++k) head += c;
    if (head == "--") {
      if (!chars.past("-->")) eof("a comment");
      return Markup::Other;
    }
    if (head == "[C") {  // <![CDATA[ ... ]]>: character data
      if (!chars.past("DATA[")) eof("CDATA");
      if (!chars.past("]]>", &text)) eof("CDATA");
      return Markup::Other;
    }
    int depth = 0;  // <!DOCTYPE ... [ internal subset ] >
    for (char d : head) depth += d == '[' ? 1 : d == ']' ? -1 : 0;
    while (chars.get(c) && !(c == '>' && depth <= 0)) depth += c == '[' ? 1 : c == ']' ? -1 : 0;
    return Markup::Other;
  }
  const bool end_tag = c == '/';
  if (!end_tag) tag.text += c;
  char quote_char = 0;
  for (;;) {
    if (!chars.get(c)) eof("a tag");
    if (quote_char) {
      if (c == quote_char) quote_char = 0;
    } else if (c == '"' || c == '\'') {
      quote_char = c;
    } else if (c == '>') {
      break;
    }
    tag.text += c;
    if (tag.text.size() > kMaxMarkup) markup_too_long(in, "XML tag");
  }
  if (end_tag) {
    while (!tag.text.empty() && is_space(tag.text.back())) tag.text.pop_back();
    return Markup::End;
  }
  if (!tag.text.empty() && tag.text.back() == '/') {
    tag.text.pop_back();
    return Markup::Empty;
  }
  return Markup::Start;
}

// Point ids in order of appearance: arithmetic while they run 1, 2, 3... (or from any start), a hash
// map as soon as they do not.
class IdMap {
 public:
  bool add(std::int64_t id) {  // false when the id is taken
    if (contiguous_) {
      if (n_ == 0) first_ = id;
      if (static_cast<std::uint64_t>(id) == static_cast<std::uint64_t>(first_) + n_) {
        ++n_;
        return true;
      }
      contiguous_ = false;
      map_.reserve(2 * n_ + 16);
      for (std::uint64_t k = 0; k < n_; ++k) map_.emplace(static_cast<std::int64_t>(static_cast<std::uint64_t>(first_) + k), static_cast<Index>(k));
    }
    const bool fresh = map_.emplace(id, static_cast<Index>(n_)).second;
    if (fresh) ++n_;
    return fresh;
  }
  Index find(std::int64_t id) const {
    if (contiguous_) {
      const std::uint64_t k = static_cast<std::uint64_t>(id) - static_cast<std::uint64_t>(first_);
      return k < n_ ? static_cast<Index>(k) : kNone;
    }
    const auto it = map_.find(id);
    return it == map_.end() ? kNone : it->second;
  }

 private:
  std::int64_t first_ = 0;
  std::uint64_t n_ = 0;
  bool contiguous_ = true;
  std::unordered_map<std::int64_t, Index> map_;
};

// Drops the points no face uses (LandXML keeps the corners of invisible faces); returns how many.
std::size_t drop_unused_points(Tin& tin) {
  std::vector<Index> remap(tin.vertices.size(), kNone);
  for (const Triangle& t : tin.triangles)
    for (Index v : t) remap[v] = 0;
  Index next = 0;
  for (std::size_t v = 0; v < remap.size(); ++v)
    if (remap[v] == 0) {
      tin.vertices[next] = tin.vertices[v];
      remap[v] = next++;
    }
  const std::size_t dropped = tin.vertices.size() - static_cast<std::size_t>(next);
  if (dropped == 0) return 0;
  tin.vertices.resize(static_cast<std::size_t>(next));
  for (Triangle& t : tin.triangles)
    for (Index& v : t) v = remap[v];
  return dropped;
}

// The TIN's boundary loops, each in the order that keeps its triangles on the left: outer rings
// counter-clockwise, holes clockwise; each starts at its lowest vertex, loops ordered by it.
std::vector<std::vector<Index>> boundary_loops(const Tin& tin) {
  std::map<Index, Index> next;
  for (std::size_t t = 0; t < tin.triangles.size(); ++t)
    for (Index i = 0; i < 3; ++i)
      if (tin.neighbours.size() == tin.triangles.size() && tin.neighbours[t][i] == kNone)
        next[tin.triangles[t][next3(i)]] = tin.triangles[t][prev3(i)];
  std::vector<std::vector<Index>> loops;
  std::set<Index> seen;
  for (const auto& [start, unused] : next) {
    if (seen.count(start)) continue;
    std::vector<Index> loop;
    for (Index v = start; seen.insert(v).second; v = next.at(v)) loop.push_back(v);
    loops.push_back(std::move(loop));
  }
  return loops;
}

// LandXML's coordinate order: northing, easting, elevation.
void put_northing_easting_z(OutputBuffer& out, const Vec3& v) {
  out.put_double(v.y);
  out.put(' ');
  out.put_double(v.x);
  out.put(' ');
  out.put_double(v.z);
}

void put_point_list(OutputBuffer& out, const Tin& tin, const std::vector<Index>& vs, bool close) {
  out.put("<PntList3D>");
  for (std::size_t i = 0; i < vs.size() + (close ? 1 : 0); ++i) {
    if (i > 0) out.put(' ');
    put_northing_easting_z(out, tin.vertices[vs[i % vs.size()]]);
  }
  out.put("</PntList3D>");
}

void put_source_data(OutputBuffer& out, const Tin& tin, const SourceLines& source) {
  out.put("      <SourceData>\n");
  if (source.boundary) {
    out.put("        <Boundaries>\n");
    std::int64_t k = 1;
    for (const std::vector<Index>& loop : boundary_loops(tin)) {
      double area2 = 0;  // twice the signed area: > 0 counter-clockwise, an outer ring
      for (std::size_t i = 0; i < loop.size(); ++i) {
        const Vec3 &a = tin.vertices[loop[i]], &b = tin.vertices[loop[(i + 1) % loop.size()]];
        area2 += a.x * b.y - b.x * a.y;
      }
      out.put("<Boundary name=\"boundary ");
      out.put_int(k++);
      out.put(area2 > 0 ? "\" bndType=\"outer\"" : "\" bndType=\"void\"");
      out.put(" edgeTrim=\"true\">");
      put_point_list(out, tin, loop, true);
      out.put("</Boundary>\n");
    }
    out.put("        </Boundaries>\n");
  }
  if (!source.breaklines.empty()) {
    out.put("        <Breaklines>\n");
    std::int64_t k = 1;
    for (const std::vector<Index>& line : source.breaklines) {
      out.put("<Breakline name=\"breakline ");
      out.put_int(k++);
      out.put("\" brkType=\"standard\">");
      put_point_list(out, tin, line, false);
      out.put("</Breakline>\n");
    }
    out.put("        </Breaklines>\n");
  }
  out.put("      </SourceData>\n");
}

}  // namespace

void write_landxml(const Tin& tin, OutputBuffer& out, std::string_view surface_name, const SourceLines& source) {
  const CrsFacts crs = crs_facts(tin.crs);
  out.put("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
  out.put("<LandXML xmlns=\"http://www.landxml.org/schema/LandXML-1.2\" "
          "xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
          "xsi:schemaLocation=\"http://www.landxml.org/schema/LandXML-1.2 "
          "http://www.landxml.org/schema/LandXML-1.2/LandXML-1.2.xsd\" version=\"1.2\" date=\"");
  out.put(timestamp("%Y-%m-%d"));
  out.put("\" time=\"");
  out.put(timestamp("%H:%M:%S"));
  out.put("\">\n  <Units>\n");
  // The coordinates are in the CRS's unit; LandXML names the two kinds of foot apart.
  if (std::abs(crs.metres_per_unit - 1200.0 / 3937.0) < 1e-9)
    out.put("    <Imperial areaUnit=\"squareFoot\" linearUnit=\"USSurveyFoot\" volumeUnit=\"cubicFeet\" "
            "temperatureUnit=\"fahrenheit\" pressureUnit=\"inchHG\"/>\n");
  else if (std::abs(crs.metres_per_unit - 0.3048) < 1e-9)
    out.put("    <Imperial areaUnit=\"squareFoot\" linearUnit=\"foot\" volumeUnit=\"cubicFeet\" "
            "temperatureUnit=\"fahrenheit\" pressureUnit=\"inchHG\"/>\n");
  else
    out.put("    <Metric areaUnit=\"squareMeter\" linearUnit=\"meter\" volumeUnit=\"cubicMeter\" "
            "temperatureUnit=\"celsius\" pressureUnit=\"milliBars\"/>\n");
  out.put("  </Units>\n");
  if (!tin.crs.empty()) {
    out.put("  <CoordinateSystem");
    if (!crs.epsg.empty()) {
      out.put(" epsgCode=\"");
      put_escaped(out, crs.epsg);
      out.put("\"");
    }
    out.put(" ogcWktCode=\"");
    put_escaped(out, tin.crs);
    out.put("\"/>\n");
  }
  out.put("  <Application name=\"tinopt\" version=\"" TINOPT_VERSION "\"/>\n");
  out.put("  <Surfaces>\n    <Surface name=\"");
  put_escaped(out, surface_name);
  out.put("\">\n");
  if (!source.empty()) put_source_data(out, tin, source);
  out.put("      <Definition surfType=\"TIN\">\n        <Pnts>\n");
  std::int64_t id = 1;
  for (const Vec3& v : tin.vertices) {
    out.put("<P id=\"");
    out.put_int(id++);
    out.put("\">");
    put_northing_easting_z(out, v);
    out.put("</P>\n");
  }
  out.put("        </Pnts>\n        <Faces>\n");
  for (const Triangle& t : tin.triangles) {
    out.put("<F>");
    out.put_int(t[0] + 1);
    out.put(' ');
    out.put_int(t[1] + 1);
    out.put(' ');
    out.put_int(t[2] + 1);
    out.put("</F>\n");
  }
  out.put("        </Faces>\n      </Definition>\n    </Surface>\n  </Surfaces>\n</LandXML>\n");
}

namespace {

// The first TIN <Surface> of a LandXML file, read markup by markup: a state machine over the elements
// (Surface > Definition > Pnts > P, Faces > F), plus the file-wide CoordinateSystem and units.
class SurfaceReader {
 public:
  SurfaceReader(InputBuffer& in, Tin& tin, LandXmlInfo& info) : in_(in), tin_(tin), info_(info) {}

  // True once the surface is complete.
  bool done() const { return state_ == State::Done; }
  // True inside <P> or <F>, whose character data are the coordinates or corners.
  bool keeps_text() const { return state_ == State::P || state_ == State::F; }

  // One start, empty or end tag (`tag`, with `text` the character data since the last tag when kept).
  void markup(Markup kind, const Tag& tag, std::string& text, std::uint64_t line) {
    const std::string_view name = kind == Markup::End ? local_name(tag.text) : tag.name();
    if (kind != Markup::End && file_wide(name, tag, line)) return;
    switch (state_) {
      case State::Searching: return searching(kind, name, tag, line);
      case State::SkipSurface:
        if (kind == Markup::End && name == "Surface") state_ = State::Searching;
        return;
      case State::Surface: return surface(kind, name, tag, line);
      case State::Definition: return definition(kind, name);
      case State::Pnts: return points(kind, name, tag, text, line);
      case State::P: return point_end(kind, name, text, line);
      case State::Faces: return faces(kind, name, tag, text, line);
      case State::F: return face_end(kind, name, text, line);
      case State::Done: return;
    }
  }

  // The checks at the end of the input, the CRS, unused points and the winding.
  void finish() {
    if (state_ != State::Done && state_ != State::Searching) {
      std::string what = "unexpected end of file inside <Surface>";
      if (!info_.surface_name.empty()) what.append(" ").append(quote(info_.surface_name));
      in_.fail_line(what);
    }
    if (tin_.vertices.empty())
      in_.fail(info_.surfaces == 0 ? "no LandXML <Surface> found (not a LandXML surface file?)"
                                   : "no TIN <Surface> with points found (" + std::to_string(info_.surfaces) +
                                         " surfaces read)");
    if (!wkt_.empty()) tin_.crs = wkt_;
    else if (!epsg_.empty()) tin_.crs = wkt_from_epsg(epsg_);
    info_.unused_points = drop_unused_points(tin_);
    // Tools differ in winding; the TIN convention is counter-clockwise.
    info_.reversed = make_counter_clockwise(tin_);
  }

 private:
  enum class State { Searching, Surface, SkipSurface, Definition, Pnts, P, Faces, F, Done };

  // The first <CoordinateSystem> and the first <Metric> or <Imperial> (units), wherever they are.
  bool file_wide(std::string_view name, const Tag& tag, std::uint64_t line) {
    if (name == "CoordinateSystem" && !have_crs_) {
      have_crs_ = true;
      tag.attr("ogcWktCode", wkt_, in_, line);
      tag.attr("epsgCode", epsg_, in_, line);
      return true;
    }
    if ((name == "Metric" || name == "Imperial") && info_.linear_unit.empty()) {
      if (!tag.attr("linearUnit", info_.linear_unit, in_, line))
        info_.linear_unit = name == "Metric" ? "meter" : "foot";
      return true;
    }
    return false;
  }

  // Into <P> or <F>, whose character data up to the end tag are kept in `text`.
  void enter(State inside, std::string& text, std::uint64_t line) {
    text.clear();
    element_line_ = line;
    state_ = inside;
  }

  // Inside <P> or <F> the only markup allowed is its end tag.
  void expect_end(Markup kind, std::string_view name, std::string_view element, const char* what,
                  std::uint64_t line) const {
    if (kind != Markup::End || name != element)
      in_.fail_line(line, "unexpected <" + std::string(name) + "> inside " + what);
  }

  void searching(Markup kind, std::string_view name, const Tag& tag, std::uint64_t line) {
    if (kind == Markup::End || name != "Surface") return;
    ++info_.surfaces;
    info_.surface_name.clear();
    tag.attr("name", info_.surface_name, in_, line);
    state_ = kind == Markup::Empty ? State::Searching : State::Surface;
  }

  void surface(Markup kind, std::string_view name, const Tag& tag, std::uint64_t line) {
    if (kind != Markup::End && name == "Definition") {
      if (tag.attr("surfType", value_, in_, line) && !iequals(value_, "TIN")) {
        state_ = State::SkipSurface;  // a grid surface: look for a TIN further on
        ++info_.skipped_surfaces;
      } else if (kind == Markup::Start) {
        state_ = State::Definition;
      }
    } else if (kind == Markup::End && name == "Surface") {
      state_ = tin_.vertices.empty() ? State::Searching : State::Done;
    }
  }

  void definition(Markup kind, std::string_view name) {
    if (kind == Markup::Start && name == "Pnts") state_ = State::Pnts;
    else if (kind == Markup::Start && name == "Faces") state_ = State::Faces;
    else if (kind == Markup::End && name == "Definition") state_ = State::Surface;
  }

  void points(Markup kind, std::string_view name, const Tag& tag, std::string& text, std::uint64_t line) {
    if (kind != Markup::End && name == "P") {
      if (!tag.attr("id", value_, in_, line)) in_.fail_line(line, "point <P> without an id");
      if (!parse_int(value_, point_id_)) in_.fail_line(line, "bad point id " + quote(value_) + " (expected an integer)");
      if (kind == Markup::Empty) in_.fail_line(line, "point " + value_ + " has no coordinates");
      enter(State::P, text, line);
    } else if (kind == Markup::End && name == "Pnts") {
      state_ = State::Definition;
    }
  }

  // </P>: the point's coordinates, northing easting elevation.
  void point_end(Markup kind, std::string_view name, const std::string& text, std::uint64_t line) {
    expect_end(kind, name, "P", "a point <P>", line);
    std::string_view rest = text;
    Vec3 v;
    // LandXML lists northing, easting, elevation: y before x.
    const std::string_view problem = parse_xyz(rest, v);
    if (!problem.empty())
      in_.fail_line(element_line_, "bad point " + std::to_string(point_id_) + ": " + std::string(problem) +
                                       " (northing easting elevation), found " + quote(text));
    if (!next_token(rest).empty())
      in_.fail_line(element_line_, "point " + std::to_string(point_id_) + " has more than three coordinates");
    if (tin_.vertices.size() >= kMaxVertices) in_.fail_line(element_line_, "too many points for 32-bit indices");
    if (!ids_.add(point_id_)) in_.fail_line(element_line_, "duplicate point id " + std::to_string(point_id_));
    tin_.vertices.push_back({v.y, v.x, v.z});
    state_ = State::Pnts;
  }

  void faces(Markup kind, std::string_view name, const Tag& tag, std::string& text, std::uint64_t line) {
    if (kind != Markup::End && name == "F") {
      face_invisible_ = tag.attr("i", value_, in_, line) && value_ == "1";
      if (kind == Markup::Empty) in_.fail_line(line, "face <F/> without corners");
      enter(State::F, text, line);
    } else if (kind == Markup::End && name == "Faces") {
      state_ = State::Definition;
    }
  }

  // </F>: the face's three corners, as point ids defined before it.
  void face_end(Markup kind, std::string_view name, const std::string& text, std::uint64_t line) {
    expect_end(kind, name, "F", "a face <F>", line);
    state_ = State::Faces;
    if (face_invisible_) {
      ++info_.invisible_faces;
      return;
    }
    std::string_view rest = text;
    Triangle t{};
    for (Index& corner : t) {
      const std::string_view token = next_token(rest);
      std::int64_t id;
      if (!parse_int(token, id))
        in_.fail_line(element_line_, token.empty() ? "face has fewer than three corners"
                                                   : "bad face corner " + quote(token) + " (expected a point id)");
      corner = ids_.find(id);
      if (corner == kNone)
        in_.fail_line(element_line_,
                      "face refers to point id " + std::to_string(id) + ", which no <P> before it defines");
    }
    if (!next_token(rest).empty())
      in_.fail_line(element_line_, "face has more than three corners; only triangles are supported");
    if (tin_.triangles.size() >= kMaxTriangles) in_.fail_line(element_line_, "too many faces");
    tin_.triangles.push_back(t);
  }

  InputBuffer& in_;
  Tin& tin_;
  LandXmlInfo& info_;
  State state_ = State::Searching;
  std::string value_, wkt_, epsg_;
  bool have_crs_ = false;
  IdMap ids_;
  std::int64_t point_id_ = 0;
  bool face_invisible_ = false;
  std::uint64_t element_line_ = 0;  // where the current <P> or <F> starts
};

}  // namespace

void read_landxml(InputBuffer& in, Tin& tin, LandXmlInfo* info) {
  LandXmlInfo local;
  LandXmlInfo& inf = info ? *info : local;
  inf = {};
  Chars chars(in);
  Tag tag;
  std::string text;
  SurfaceReader surface(in, tin, inf);
  while (!surface.done()) {
    if (!surface.keeps_text()) text.clear();  // CDATA outside <P> and <F> is not kept either
    if (!chars.to_markup(surface.keeps_text() ? &text : nullptr)) break;
    const std::uint64_t line = chars.line();
    const Markup kind = read_markup(chars, in, tag, text);
    if (kind != Markup::Other) surface.markup(kind, tag, text, line);
  }
  surface.finish();
}

}  // namespace tinopt
