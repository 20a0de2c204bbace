// Text point reader: one line parser, fed either a whole in-memory string or a file block by block.
#include "io/text_reader.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <system_error>
#include <vector>

#include "core/error.h"
#include "core/number_list.h"

namespace tinopt {
namespace {

constexpr std::size_t kBlockSize = std::size_t{4} << 20;  // large reads amortise syscalls; a few MiB keeps memory flat
// Ceiling: one line at most 1 MiB (point lines are < 200 bytes); a longer one is refused without buffering it.
constexpr std::size_t kMaxLine = std::size_t{1} << 20;
constexpr std::size_t kMinPointLine = 6;                  // "1 2 3\n": no file holds more points than bytes / 6
constexpr char kBlanks = ' ';                             // separator value meaning "runs of spaces/tabs"
constexpr const char* kRoleNames[3] = {"x", "y", "z"};

struct ColumnName {
  std::string_view name;
  int role;     // 0 = x, 1 = y, 2 = z
  bool lonlat;  // a geographic name: the values are probably degrees
};

constexpr ColumnName kColumnNames[] = {
    {"x", 0, false},        {"east", 0, false},      {"easting", 0, false},  {"e", 0, false},
    {"lon", 0, true},       {"long", 0, true},       {"longitude", 0, true}, {"lng", 0, true},
    {"x_coord", 0, false},  {"xcoord", 0, false},    {"coord_x", 0, false},  {"y", 1, false},
    {"north", 1, false},    {"northing", 1, false},  {"n", 1, false},        {"lat", 1, true},
    {"latitude", 1, true},  {"y_coord", 1, false},   {"ycoord", 1, false},   {"coord_y", 1, false},
    {"z", 2, false},        {"height", 2, false},    {"elevation", 2, false}, {"elev", 2, false},
    {"ele", 2, false},      {"h", 2, false},         {"alt", 2, false},      {"altitude", 2, false},
    {"z_coord", 2, false},  {"zcoord", 2, false},    {"coord_z", 2, false},
};

bool is_blank(char c) { return c == ' ' || c == '\t'; }

const char* skip_blanks(const char* p, const char* e) {
  while (p != e && is_blank(*p)) ++p;
  return p;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

// from_chars rejects the leading '+' that some exporters write, so step over it.
std::from_chars_result parse_double(const char* p, const char* e, double& v) {
  if (e - p > 1 && *p == '+' && p[1] != '-' && p[1] != '+') ++p;
  return std::from_chars(p, e, v);
}

// Out-of-range values still count as numbers here so that the data line reports them precisely.
bool is_number(std::string_view s) {
  double v;
  const auto [ptr, ec] = parse_double(s.data(), s.data() + s.size(), v);
  return (ec == std::errc() || ec == std::errc::result_out_of_range) && ptr == s.data() + s.size();
}

bool is_integer(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// Semicolon first: files that use ';' often use ',' as the decimal mark.
char detect_separator(std::string_view s) {
  if (s.find(';') != std::string_view::npos) return ';';
  if (s.find(',') != std::string_view::npos) return ',';
  if (s.find_first_of(" \t") != std::string_view::npos) return kBlanks;
  return 0;
}

// Slow general split, used only for the first lines and the header; `s` is trimmed and comment-free.
std::vector<std::string_view> split_fields(std::string_view s, char sep) {
  std::vector<std::string_view> fields;
  if (sep == ',' || sep == ';') {
    for (std::size_t start = 0;;) {
      const std::size_t end = s.find(sep, start);
      fields.push_back(trim(s.substr(start, end - start)));
      if (end == std::string_view::npos) break;
      start = end + 1;
    }
    return fields;
  }
  for (std::size_t start = 0; start < s.size();) {
    const std::size_t end = std::min(s.find_first_of(" \t", start), s.size());
    fields.push_back(s.substr(start, end - start));
    start = s.find_first_not_of(" \t", end);
  }
  return fields;
}

std::string header_name(std::string_view field) {
  field = trim(field);
  if (field.size() >= 2 && (field.front() == '"' || field.front() == '\'') && field.back() == field.front())
    field = trim(field.substr(1, field.size() - 2));
  std::string name(field);
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return name;
}

const ColumnName* find_column_name(std::string_view name) {
  for (const ColumnName& known : kColumnNames)
    if (known.name == name) return &known;
  return nullptr;
}

std::string accepted_names() {
  std::string text;
  for (int role = 0; role < 3; ++role) {
    if (role) text += "; ";
    text += kRoleNames[role];
    text += ':';
    for (const ColumnName& known : kColumnNames)
      if (known.role == role) (text += ' ') += known.name;
  }
  return text;
}

// A field as shown in a message: control bytes masked and length capped so the message stays one short line.
std::string shown(std::string_view field) {
  constexpr std::size_t kMax = 40;
  std::string text(field.substr(0, kMax));
  for (char& c : text)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  return field.size() > kMax ? text + "..." : text;
}

// Empty when the 1-based columns are usable, else what is wrong with them.
std::string column_problem(const std::array<int, 3>& columns) {
  for (int i = 0; i < 3; ++i) {
    if (columns[i] < 1) return "column numbers start at 1, got " + std::to_string(columns[i]);
    for (int j = 0; j < i; ++j)
      if (columns[j] == columns[i]) return "column " + std::to_string(columns[i]) + " is used twice";
  }
  return {};
}

class LineParser {
 public:
  LineParser(std::string name, const TextReadOptions& options) : name_(std::move(name)), options_(options) {
    explicit_ = options.columns != std::array<int, 3>{0, 0, 0};
    if (explicit_) {
      const std::string problem = column_problem(options.columns);
      if (!problem.empty()) throw Error(name_ + ": invalid columns: " + problem);
    }
  }

  // One physical line without its '\n'.
  void feed(const char* b, const char* e) {
    ++line_;
    if (static_cast<std::size_t>(e - b) > kMaxLine)
      fail("line longer than " + std::to_string(kMaxLine) + " bytes (1 MiB); is this a text point file?");
    if (b != e && e[-1] == '\r') --e;
    if (in_data_)
      data_line(b, e);
    else
      start_line(b, e);
  }

  // Reserves for `total_bytes` of text as dense in lines as `sample`, so a big vector is not regrown repeatedly;
  // never more points than the file can hold (a file of blank lines is not a promise of points).
  void reserve_like(std::string_view sample, double total_bytes, std::size_t at_most) {
    if (sample.empty()) return;
    const double lines = static_cast<double>(std::count(sample.begin(), sample.end(), '\n')) + 1;
    const double estimate = 1.02 * lines * total_bytes / static_cast<double>(sample.size());
    cloud_.points.reserve(std::min(at_most, static_cast<std::size_t>(std::min(estimate, total_bytes / kMinPointLine + 1))));
  }

  void hand_over(const PointRunFn& runs) { hand_over_run(cloud_, runs, handed_); }

  PointCloud finish(TextReadStats* stats) {
    if (stats) {
      stats->lines = line_;
      stats->points = handed_ + cloud_.points.size();
      stats->skipped_lines = skipped_;
      stats->header = header_;
      stats->columns = columns_;
    }
    if (handed_ + cloud_.points.size() == 0) throw Error(name_ + ": no points found");
    return std::move(cloud_);
  }

 private:
  [[noreturn]] void fail(const std::string& problem) const {
    throw Error(name_ + ":" + std::to_string(line_) + ": " + problem);
  }

  // Lines before the first data line: BOM, comments, separator detection, header and .pts count line.
  void start_line(const char* b, const char* e) {
    if (line_ == 1 && e - b >= 3 && std::memcmp(b, "\xEF\xBB\xBF", 3) == 0) b += 3;
    std::string_view content(b, static_cast<std::size_t>(e - b));
    content = trim(content.substr(0, content.find('#')));
    if (content.empty()) {
      ++skipped_;
      return;
    }
    if (sep_ == 0) sep_ = detect_separator(content);
    const std::vector<std::string_view> fields = split_fields(content, sep_);
    const bool first = !seen_content_;
    seen_content_ = true;
    if (first && is_header(fields)) {
      read_header(fields);
      ++skipped_;
      start_data();
      return;
    }
    if (first && fields.size() == 1 && is_integer(fields[0])) {  // Leica .pts point count
      ++skipped_;
      return;
    }
    start_data();
    data_line(b, e);
  }

  // Words where x, y, z would be read make a header; a mix of numbers and words there counts only if the
  // names give x, y and z, so "1 2 1.5x" or "1 2 3 ground" are data lines, reported or read as such.
  bool is_header(const std::vector<std::string_view>& fields) const {
    const std::array<int, 3> at = explicit_ ? options_.columns : std::array<int, 3>{1, 2, 3};
    int numbers = 0, words = 0;
    for (int column : at) {
      const std::size_t i = static_cast<std::size_t>(column - 1);
      if (i < fields.size() && !fields[i].empty()) ++(is_number(fields[i]) ? numbers : words);
    }
    if (words == 0) return false;
    return numbers == 0 || (!explicit_ && names_all(fields));
  }

  static bool names_all(const std::vector<std::string_view>& fields) {
    unsigned roles = 0;
    for (std::string_view field : fields)
      if (const ColumnName* known = find_column_name(header_name(field))) roles |= 1u << known->role;
    return roles == 7u;
  }

  void read_header(const std::vector<std::string_view>& fields) {
    header_ = true;
    if (explicit_) {
      columns_ = options_.columns;
    } else {
      columns_ = named_columns(fields);
    }
    for (int role = 0; role < 2; ++role) {
      const std::size_t index = static_cast<std::size_t>(columns_[role] - 1);
      const ColumnName* known = index < fields.size() ? find_column_name(header_name(fields[index])) : nullptr;
      if (known && known->lonlat) cloud_.lonlat_named = true;
    }
  }

  std::array<int, 3> named_columns(const std::vector<std::string_view>& fields) const {
    std::array<int, 3> found{0, 0, 0};
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const ColumnName* known = find_column_name(header_name(fields[i]));
      if (!known) continue;
      if (found[known->role] != 0)
        fail("header columns " + std::to_string(found[known->role]) + " and " + std::to_string(i + 1) +
             " both name " + kRoleNames[known->role] + "; choose the columns with --columns X,Y,Z");
      found[known->role] = static_cast<int>(i) + 1;
    }
    std::string missing;
    for (int role = 0; role < 3; ++role)
      if (found[role] == 0) missing += (missing.empty() ? "" : ", ") + std::string(kRoleNames[role]);
    if (!missing.empty())
      fail("header '" + shown(join(fields)) + "' has no column named " + missing +
           " (accepted names, any case: " + accepted_names() + "); or choose the columns with --columns X,Y,Z");
    return found;
  }

  std::string join(const std::vector<std::string_view>& fields) const {
    std::string text;
    for (std::string_view f : fields) text += (text.empty() ? "" : std::string(1, sep_)) + std::string(f);
    return text;
  }

  void start_data() {
    if (sep_ == 0) sep_ = kBlanks;
    if (!header_) columns_ = explicit_ ? options_.columns : std::array<int, 3>{1, 2, 3};
    max_column_ = *std::max_element(columns_.begin(), columns_.end());
    role_of_.assign(static_cast<std::size_t>(max_column_), -1);
    for (int role = 0; role < 3; ++role) role_of_[static_cast<std::size_t>(columns_[role] - 1)] = static_cast<signed char>(role);
    in_data_ = true;
  }

  void data_line(const char* b, const char* e) {
    if (sep_ == kBlanks)
      blank_separated_line(b, e);
    else
      char_separated_line(b, e);
  }

  // Hot path for "x y z": fields are runs of non-blanks; stops reading at the last column needed.
  void blank_separated_line(const char* p, const char* e) {
    double v[3] = {0, 0, 0};
    int field = 0;
    for (;;) {
      p = skip_blanks(p, e);
      if (p == e || *p == '#') break;
      const int role = role_of_[static_cast<std::size_t>(field)];
      if (role >= 0)
        p = number(p, e, field, v[role]);
      else
        while (p != e && !is_blank(*p) && *p != '#') ++p;
      if (++field == max_column_) break;
    }
    if (field == 0) {  // blank or comment line
      ++skipped_;
      return;
    }
    if (field < max_column_) fail(too_few(field));
    add_point(v);
  }

  // Hot path for "x,y,z" / "x;y;z": blanks around fields are allowed, an empty field is an error.
  void char_separated_line(const char* p, const char* e) {
    p = skip_blanks(p, e);
    if (p == e || *p == '#') {  // blank or comment line
      ++skipped_;
      return;
    }
    double v[3] = {0, 0, 0};
    int field = 0;
    for (;;) {
      p = skip_blanks(p, e);
      if (p == e || *p == sep_ || *p == '#') fail("empty field " + std::to_string(field + 1));
      const int role = role_of_[static_cast<std::size_t>(field)];
      if (role >= 0)
        p = number(p, e, field, v[role]);
      else
        while (p != e && *p != sep_ && *p != '#') ++p;
      if (++field == max_column_ || p == e || *p == '#') break;
      ++p;  // the separator
    }
    if (field < max_column_) fail(too_few(field));
    add_point(v);
  }

  // Parses the number at p; returns the position of the separator (or line end) after it.
  const char* number(const char* p, const char* e, int field, double& v) const {
    const auto [ptr, ec] = parse_double(p, e, v);
    if (ec == std::errc()) {
      if (sep_ == kBlanks) {
        if (ptr == e || is_blank(*ptr) || *ptr == '#') return ptr;
      } else {
        const char* q = skip_blanks(ptr, e);
        if (q == e || *q == sep_ || *q == '#') return q;
      }
    }
    bad_number(p, e, field);
  }

  [[noreturn]] void bad_number(const char* p, const char* e, int field) const {
    const char* end = p;
    while (end != e && *end != '#' && (sep_ == kBlanks ? !is_blank(*end) : *end != sep_)) ++end;
    const std::string_view text = trim(std::string_view(p, static_cast<std::size_t>(end - p)));
    const bool range = is_number(text);  // it parsed but does not fit a double
    fail("field " + std::to_string(field + 1) + " '" + shown(text) + "' " + (range ? "is out of range" : "is not a number"));
  }

  std::string too_few(int found) const {
    return "expected at least " + std::to_string(max_column_) + " columns, found " + std::to_string(found);
  }

  void add_point(const double (&v)[3]) {
    for (int role = 0; role < 3; ++role)
      if (!std::isfinite(v[role])) fail(std::string(kRoleNames[role]) + (std::isnan(v[role]) ? " is NaN" : " is infinite"));
    cloud_.points.push_back(Vec3{v[0], v[1], v[2]});
  }

  std::string name_;
  TextReadOptions options_;
  bool explicit_ = false;      // options chose the columns
  std::size_t line_ = 0;       // 1-based number of the line being parsed
  std::size_t skipped_ = 0;
  char sep_ = 0;               // 0 until a line shows it, then kBlanks, ',' or ';'
  bool seen_content_ = false;  // a non-comment line was seen (only the first may be a header)
  bool header_ = false;
  bool in_data_ = false;
  std::array<int, 3> columns_{0, 0, 0};  // 1-based
  int max_column_ = 0;
  std::vector<signed char> role_of_;     // 0-based column -> 0/1/2 for x/y/z, -1 ignored
  PointCloud cloud_;
  std::size_t handed_ = 0;  // points already given to the runs
};

// Feeds every complete line of [data, data+size) and returns the bytes used; `last` also feeds an unterminated tail.
std::size_t feed_lines(LineParser& parser, const char* data, std::size_t size, bool last) {
  const char* p = data;
  const char* const end = data + size;
  while (p != end) {
    const char* nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    if (!nl) {
      if (!last) break;
      nl = end;
    }
    parser.feed(p, nl);
    p = nl == end ? end : nl + 1;
  }
  return static_cast<std::size_t>(p - data);
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

PointCloud parse_text_points(std::string_view text, const std::string& name, const TextReadOptions& options,
                             TextReadStats* stats) {
  LineParser parser(name, options);
  parser.reserve_like(text.substr(0, kBlockSize), static_cast<double>(text.size()), SIZE_MAX);
  feed_lines(parser, text.data(), text.size(), true);
  return parser.finish(stats);
}

PointCloud read_text_points(const std::string& path, const TextReadOptions& options, TextReadStats* stats,
                            const ProgressFn& progress, const PointRunFn& runs) {
  const std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
  if (!file) throw Error(path + ": cannot open: " + std::strerror(errno));
  std::error_code ec;
  const std::uintmax_t file_size = std::filesystem::file_size(path, ec);
  const double total = ec ? 0.0 : static_cast<double>(file_size);  // 0: size unknown, no fractions

  LineParser parser(path, options);
  std::vector<char> buffer(kBlockSize + kMaxLine);  // room for a carried partial line plus a full block
  std::size_t carried = 0;
  double done = 0;
  for (bool first = true;; first = false) {
    const std::size_t wanted = buffer.size() - carried;
    const std::size_t got = std::fread(buffer.data() + carried, 1, wanted, file.get());
    if (std::ferror(file.get())) throw Error(path + ": cannot read: " + std::strerror(errno));
    const bool last = got < wanted;  // fread is only short at end of file (errors are caught above)
    const std::size_t size = carried + got;
    if (first)
      parser.reserve_like(std::string_view(buffer.data(), size), std::max(total, static_cast<double>(size)),
                          runs ? 2 * kPointRun : SIZE_MAX);
    const std::size_t used = feed_lines(parser, buffer.data(), size, last);
    parser.hand_over(runs);
    carried = size - used;
    if (carried > kMaxLine) parser.feed(buffer.data() + used, buffer.data() + size);  // throws: line too long
    std::memmove(buffer.data(), buffer.data() + used, carried);
    done += static_cast<double>(got);
    if (last) break;
    if (progress && total > 0) progress(std::min(1.0, done / total));
  }
  if (progress) progress(1.0);
  return parser.finish(stats);
}

std::array<int, 3> parse_column_list(const std::string& spec) {
  const std::string usage = "--columns '" + shown(spec) + "': ";
  const std::vector<long long> list =
      parse_integer_list(spec, "--columns", -1000000, 1000000, 3, "(x,y,z), like 2,3,4");
  const std::array<int, 3> columns{static_cast<int>(list[0]), static_cast<int>(list[1]), static_cast<int>(list[2])};
  const std::string problem = column_problem(columns);
  if (!problem.empty()) throw Error(usage + problem);
  return columns;
}

}  // namespace tinopt
