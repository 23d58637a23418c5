// Reading an all-quad mesh and saying why a file is not usable.
#ifndef CGAL_QUAD_MESH_STRUCTURE_READ_QUAD_MESH_H
#define CGAL_QUAD_MESH_STRUCTURE_READ_QUAD_MESH_H

#include <CGAL/Quad_mesh_structure/check_quad_mesh.h>
#include <CGAL/Quad_mesh_structure/parameters.h>

#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/boost/graph/helpers.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <functional>
#include <map>
#include <numeric>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {
namespace internal {

// --- bounded parsers ----------------------------------------------------------------------
//
// OFF and OBJ are parsed here, PLY is checked here and then parsed by CGAL. The reasons:
// CGAL 5.5's readers size vectors from header counts and per-face corner counts before
// reading them (`OFF\n999999999 999999999 0` or a face `999999999 0 1 2` allocate
// gigabytes), cast parsed doubles to std::size_t (undefined for -1 or 1e20), misread
// binary OFF (they ignore each face's colour count), accept SKEL files as faces, and dereference
// a null property for a PLY coordinate of an integer type. These parsers never allocate more
// than the file's size justifies, and say at which line and why a file is rejected.

/// A message safe for one line of output: control bytes become spaces.
inline std::string one_line(std::string s)
{
  for(char& c : s)
    if(static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      c = ' ';
  return s;
}

/// A token of the file, quoted for a message: short, non-printable bytes as '?'.
inline std::string quote_token(const std::string& t)
{
  std::string r = "'";
  for(std::size_t i = 0; i < t.size() && i < 24; ++i) {
    const unsigned char c = static_cast<unsigned char>(t[i]);
    r += (c >= 0x20 && c < 0x7f) ? char(c) : '?';
  }
  if(t.size() > 24)
    r += "...";
  return r + "'";
}

inline Mesh_check defect_at(Mesh_defect d, std::size_t line, const std::string& m)
{
  std::ostringstream os;
  os << "line " << line << ": " << m;
  return defect(d, os.str());
}

inline Mesh_check truncated(const std::string& what, std::size_t got, std::size_t expected)
{
  std::ostringstream os;
  os << "the file ends after " << got << " of " << expected << " " << what << " (truncated?)";
  return defect(Mesh_defect::unreadable_file, os.str());
}

enum class Number { ok, not_a_number, nan_or_inf_literal, overflow };

/// A whole token as a real number, with the syntax of CGAL's text parsers: sign, digits, '.',
/// exponent. The literals nan/inf are refused as CGAL does; 1e999 overflows to infinity.
inline Number parse_real(const std::string& t, double& d)
{
  if(t.empty())
    return Number::not_a_number;
  std::size_t i = (t[0] == '+' || t[0] == '-') ? 1 : 0;
  if(t.size() >= i + 3) {
    std::string w;
    for(std::size_t k = i; k < i + 3; ++k)
      w += char(std::tolower(static_cast<unsigned char>(t[k])));
    if(w == "nan" || w == "inf")
      return Number::nan_or_inf_literal;
  }
  for(char c : t)
    if(!(std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == 'e' || c == 'E' || c == '+' || c == '-'))
      return Number::not_a_number;
  char* end = nullptr;
  d = std::strtod(t.c_str(), &end);
  if(end == t.c_str() || *end != '\0')
    return Number::not_a_number;
  return std::isfinite(d) ? Number::ok : Number::overflow;
}

enum class Integer { ok, not_an_integer, out_of_range };

/// A whole token as an integer; an integral real such as "4.0" is accepted too (CGAL's OFF
/// parser reads indices as doubles). Values beyond +-2^62 are out of range.
inline Integer parse_integer(const std::string& t, long long& v)
{
  const long long limit = 1LL << 62;
  std::size_t i = (!t.empty() && (t[0] == '+' || t[0] == '-')) ? 1 : 0;
  bool digits = i < t.size();
  for(std::size_t k = i; k < t.size(); ++k)
    digits = digits && std::isdigit(static_cast<unsigned char>(t[k]));
  if(digits) {
    errno = 0;
    v = std::strtoll(t.c_str(), nullptr, 10);
    return (errno == ERANGE || v > limit || v < -limit) ? Integer::out_of_range : Integer::ok;
  }
  double d = 0;
  const Number n = parse_real(t, d);
  if(n == Number::overflow)
    return Integer::out_of_range;
  if(n != Number::ok || d != std::floor(d))
    return Integer::not_an_integer;
  if(d > double(limit) || d < -double(limit))
    return Integer::out_of_range;
  v = static_cast<long long>(d);
  return Integer::ok;
}

inline void split_tokens(const std::string& d, std::size_t b, std::size_t e, std::vector<std::string>& out)
{
  out.clear();
  std::size_t i = b;
  while(i < e) {
    while(i < e && std::isspace(static_cast<unsigned char>(d[i]))) ++i;
    std::size_t j = i;
    while(j < e && !std::isspace(static_cast<unsigned char>(d[j]))) ++j;
    if(j > i)
      out.emplace_back(d, i, j - i);
    i = j;
  }
}

/// Lines of a text, '#' comments removed; `next()` skips lines without tokens.
class Line_reader
{
  const std::string& d_;
  std::size_t pos_, line_;
public:
  Line_reader(const std::string& d, std::size_t pos, std::size_t line) : d_(d), pos_(pos), line_(line) {}
  std::size_t line() const { return line_; }
  bool next(std::vector<std::string>& tokens, bool skip_empty = true)
  {
    while(pos_ < d_.size()) {
      std::size_t e = d_.find('\n', pos_);
      if(e == std::string::npos) e = d_.size();
      const void* hash = std::memchr(d_.data() + pos_, '#', e - pos_);
      const std::size_t c = hash ? std::size_t(static_cast<const char*>(hash) - d_.data()) : e;
      split_tokens(d_, pos_, c, tokens);
      pos_ = e + 1;
      ++line_;
      if(!tokens.empty() || !skip_empty)
        return true;
    }
    return false;
  }
};

inline const char* number_problem(Number n)
{
  return n == Number::nan_or_inf_literal
           ? "is not a number (NaN and infinity are not accepted in text files)"
           : "is not a number";
}

/// Reads the coordinates of a vertex from tokens[first..]: three, and a fourth when
/// `homogeneous`. Returns the defect or none.
template <class Point>
Mesh_check parse_vertex(const std::vector<std::string>& tokens, std::size_t first, bool homogeneous,
                        std::size_t line, std::size_t index, std::vector<Point>& points)
{
  const std::size_t n = homogeneous ? 4 : 3;
  double c[4] = {0, 0, 0, 1};
  if(tokens.size() < first + n) {
    std::ostringstream os;
    os << "vertex " << index << " has " << tokens.size() - first << " coordinates, " << n << " are needed";
    return defect_at(Mesh_defect::unreadable_file, line, os.str());
  }
  for(std::size_t k = 0; k < n; ++k) {
    const Number r = parse_real(tokens[first + k], c[k]);
    if(r == Number::overflow) {
      std::ostringstream os;
      os << "vertex " << index << " has the coordinate " << quote_token(tokens[first + k])
         << ", which overflows to infinity";
      return defect_at(Mesh_defect::non_finite_coordinate, line, os.str());
    }
    if(r != Number::ok) {
      std::ostringstream os;
      os << "vertex " << index << ": " << quote_token(tokens[first + k]) << " " << number_problem(r);
      return defect_at(Mesh_defect::unreadable_file, line, os.str());
    }
  }
  points.emplace_back(c[0] / c[3], c[1] / c[3], c[2] / c[3]);
  return Mesh_check{};
}

inline bool read_be32(const std::string& d, std::size_t& pos, std::uint32_t& v)
{
  if(d.size() - pos < 4 || pos > d.size())
    return false;
  v = 0;
  for(int k = 0; k < 4; ++k)
    v = (v << 8) | static_cast<unsigned char>(d[pos + k]);
  pos += 4;
  return true;
}

inline std::int32_t as_int32(std::uint32_t u)
{
  std::int32_t i;
  std::memcpy(&i, &u, 4);
  return i;
}

/// Binary OFF (Geomview): big-endian int32 counts, float32 coordinates, faces of int32
/// `n i_1 .. i_n k c_1 .. c_k` with k colour components (0 to 4).
template <class Point>
Mesh_check parse_binary_off(const std::string& d, std::size_t pos, std::vector<Point>& points,
                            std::vector<std::vector<std::size_t> >& polygons)
{
  std::uint32_t u[3];
  for(auto& x : u)
    if(!read_be32(d, pos, x))
      return defect(Mesh_defect::unreadable_file, "the binary OFF header is truncated");
  const std::int32_t nv = as_int32(u[0]), nf = as_int32(u[1]);
  if(nv < 0 || nf < 0) {
    std::ostringstream os;
    os << "the binary OFF header declares " << nv << " vertices and " << nf << " faces";
    return defect(Mesh_defect::unreadable_file, os.str());
  }
  const std::size_t rest = d.size() - pos;
  if(std::uint64_t(nv) * 12 + std::uint64_t(nf) * 4 > rest) {
    std::ostringstream os;
    os << "the header declares " << nv << " vertices and " << nf << " faces but only " << rest
       << " bytes follow: the file is truncated or its header is corrupt";
    return defect(Mesh_defect::unreadable_file, os.str());
  }
  points.reserve(std::size_t(nv));
  for(std::int32_t i = 0; i < nv; ++i) {
    float c[3];
    for(auto& x : c) {
      std::uint32_t b;
      read_be32(d, pos, b); // the size check above guarantees the bytes
      std::memcpy(&x, &b, 4);
    }
    points.emplace_back(double(c[0]), double(c[1]), double(c[2]));
  }
  polygons.reserve(std::size_t(nf));
  for(std::int32_t f = 0; f < nf; ++f) {
    std::uint32_t b;
    if(!read_be32(d, pos, b))
      return truncated("faces", std::size_t(f), std::size_t(nf));
    const std::int32_t n = as_int32(b);
    if(n < 0 || std::uint64_t(n) * 4 > d.size() - pos) {
      std::ostringstream os;
      os << "binary face " << f << " declares " << n << " corners, more than the file holds";
      return defect(Mesh_defect::unreadable_file, os.str());
    }
    polygons.emplace_back();
    polygons.back().reserve(std::size_t(n));
    for(std::int32_t k = 0; k < n; ++k) {
      read_be32(d, pos, b);
      const std::int32_t v = as_int32(b);
      if(v < 0 || v >= nv) {
        std::ostringstream os;
        os << "binary face " << f << " uses vertex " << v << ", valid indices are 0 to " << nv - 1;
        return defect(Mesh_defect::index_out_of_range, os.str());
      }
      polygons.back().push_back(std::size_t(v));
    }
    if(pos == d.size() && f + 1 == nf)
      break; // tolerate a missing colour count after the last face
    if(!read_be32(d, pos, b))
      return truncated("faces", std::size_t(f), std::size_t(nf));
    const std::int32_t k = as_int32(b);
    if(k < 0 || k > 4 || std::uint64_t(k) * 4 > d.size() - pos) {
      std::ostringstream os;
      os << "binary face " << f << " has " << k << " colour components (0 to 4 expected)";
      return defect(Mesh_defect::unreadable_file, os.str());
    }
    pos += std::size_t(k) * 4;
  }
  return Mesh_check{};
}

/// OFF, ASCII or binary, with the variants [ST][C][N][4]OFF of CGAL's reader (texture,
/// colour and normal entries are skipped).
template <class Point>
Mesh_check parse_off(const std::string& d, std::vector<Point>& points,
                     std::vector<std::vector<std::size_t> >& polygons)
{
  using M = Mesh_defect;
  // Header tokens: whitespace and '#' comments between them.
  std::size_t pos = 0, line = 1;
  auto token = [&](std::string& t) {
    t.clear();
    for(;;) {
      while(pos < d.size() && std::isspace(static_cast<unsigned char>(d[pos])))
        line += d[pos++] == '\n' ? 1 : 0;
      if(pos < d.size() && d[pos] == '#') {
        while(pos < d.size() && d[pos] != '\n') ++pos;
        continue;
      }
      break;
    }
    const std::size_t b = pos;
    while(pos < d.size() && !std::isspace(static_cast<unsigned char>(d[pos]))) ++pos;
    t.assign(d, b, pos - b);
    return !t.empty();
  };
  std::string kw;
  if(!token(kw))
    return defect(M::unreadable_file, "the file has no OFF header (only whitespace or comments)");
  std::size_t j = 0;
  if(kw.compare(0, 2, "ST") == 0) j += 2;
  if(j < kw.size() && kw[j] == 'C') ++j;
  const bool normals = j < kw.size() && kw[j] == 'N';
  if(normals) ++j;
  const bool homogeneous = j < kw.size() && kw[j] == '4';
  if(homogeneous) ++j;
  if(j < kw.size() && kw[j] == 'n')
    return defect(M::unreadable_file, "n-dimensional OFF (" + quote_token(kw) + ") is not supported");
  if(kw.substr(j) == "SKEL")
    return defect(M::unreadable_file, "a SKEL file describes polylines, not faces");
  if(kw.substr(j) != "OFF")
    return defect_at(M::unreadable_file, line, "expected an OFF header keyword such as OFF or COFF, found " + quote_token(kw));
  (void)normals;
  std::string t[3];
  if(!token(t[0]))
    return defect(M::unreadable_file, "the OFF header has no vertex, face and edge counts");
  if(t[0] == "BINARY") {
    if(j != 0)
      return defect(M::unreadable_file, "binary " + quote_token(kw) + " is not supported, only plain binary OFF");
    if(pos < d.size() && d[pos] == '\n')
      ++pos;
    else
      while(pos < d.size() && d[pos++] != '\n') {}
    return parse_binary_off(d, pos, points, polygons);
  }
  if(!token(t[1]) || !token(t[2]))
    return defect_at(M::unreadable_file, line, "the OFF header needs three counts: vertices, faces, edges");
  long long n[3];
  for(int k = 0; k < 3; ++k)
    if(parse_integer(t[k], n[k]) != Integer::ok || n[k] < 0 || n[k] > INT_MAX)
      return defect_at(M::unreadable_file, line, "the OFF header count " + quote_token(t[k]) +
                                                   " is not an integer between 0 and 2^31-1");
  const std::size_t nv = std::size_t(n[0]), nf = std::size_t(n[1]);
  // Every vertex line has at least 5 characters and a line end, every face line 1 and a line end.
  const std::size_t rest = d.size() - pos;
  if(std::uint64_t(nv) * 6 + std::uint64_t(nf) * 2 > std::uint64_t(rest) + 1) {
    std::ostringstream os;
    os << "the header declares " << nv << " vertices and " << nf << " faces but only " << rest
       << " bytes follow: the file is truncated or its header is corrupt";
    return defect(M::unreadable_file, os.str());
  }
  points.reserve(nv);
  polygons.reserve(nf);
  Line_reader lines(d, pos, line - 1);
  std::vector<std::string> tok;
  for(std::size_t i = 0; i < nv; ++i) {
    if(!lines.next(tok))
      return truncated("vertices", i, nv);
    Mesh_check c = parse_vertex(tok, 0, homogeneous, lines.line(), i, points);
    if(!c)
      return c;
  }
  for(std::size_t f = 0; f < nf; ++f) {
    if(!lines.next(tok))
      return truncated("faces", f, nf);
    long long k = 0;
    if(parse_integer(tok[0], k) != Integer::ok || k < 0) {
      std::ostringstream os;
      os << "face " << f << " starts with " << quote_token(tok[0]) << ", not a number of corners";
      return defect_at(M::unreadable_file, lines.line(), os.str());
    }
    if(std::size_t(k) > tok.size() - 1) {
      std::ostringstream os;
      os << "face " << f << " declares " << k << " corners but lists " << tok.size() - 1 << " indices";
      return defect_at(M::unreadable_file, lines.line(), os.str());
    }
    polygons.emplace_back();
    polygons.back().reserve(std::size_t(k));
    for(std::size_t c = 1; c <= std::size_t(k); ++c) {
      long long v = 0;
      const Integer r = parse_integer(tok[c], v);
      if(r == Integer::not_an_integer) {
        std::ostringstream os;
        os << "face " << f << ": " << quote_token(tok[c]) << " is not a vertex index";
        return defect_at(M::unreadable_file, lines.line(), os.str());
      }
      if(r == Integer::out_of_range || v < 0 || std::size_t(v) >= nv) {
        std::ostringstream os;
        os << "face " << f << " uses vertex " << quote_token(tok[c]) << ", valid indices are 0 to "
           << (long long)(nv) - 1;
        return defect_at(M::index_out_of_range, lines.line(), os.str());
      }
      polygons.back().push_back(std::size_t(v));
    }
  }
  return Mesh_check{};
}

/// Wavefront OBJ: `v` and `f` lines (corners `v`, `v/t`, `v//n`, `v/t/n`; 1-based, negative
/// ones relative to the vertices read so far); the other statements CGAL knows are ignored.
template <class Point>
Mesh_check parse_obj(const std::string& d, std::vector<Point>& points,
                     std::vector<std::vector<std::size_t> >& polygons)
{
  using M = Mesh_defect;
  static const char* const ignored[] = {
    "vt", "vn", "vp", "l", "p", "o", "g", "s", "mg", "usemtl", "mtllib", "bevel", "lod", "ctech",
    "c_interp", "usemap", "stech", "d_interp", "shadow_obj", "trace_obj", "cstype", "deg", "step",
    "bmat", "con", "curv", "curv2", "surf", "parm", "trim", "hole", "scrv", "sp", "end", "bsp", "bzp",
    "cdc", "cdp", "res"};
  Line_reader lines(d, 0, 0);
  std::vector<std::string> tok;
  std::size_t max_index = 0, max_line = 0; // largest positive (0-based) index and its line
  bool any_positive = false;
  while(lines.next(tok)) {
    const std::string& s = tok[0];
    if(s == "v") {
      Mesh_check c = parse_vertex(tok, 1, false, lines.line(), points.size(), points);
      if(!c)
        return c;
    } else if(s == "f") {
      polygons.emplace_back();
      for(std::size_t k = 1; k < tok.size(); ++k) {
        const std::string idx = tok[k].substr(0, tok[k].find('/'));
        long long v = 0;
        const Integer r = parse_integer(idx, v);
        if(r == Integer::not_an_integer)
          return defect_at(M::unreadable_file, lines.line(), quote_token(tok[k]) + " is not a face corner");
        std::ostringstream os;
        if(r == Integer::out_of_range || v == 0 || (v < 0 && std::size_t(-v) > points.size())) {
          os << "the face uses vertex " << quote_token(idx) << " but ";
          if(v == 0 && r == Integer::ok)
            os << "OBJ indices start at 1";
          else
            os << points.size() << " vertices are defined before it";
          return defect_at(M::index_out_of_range, lines.line(), os.str());
        }
        const std::size_t i = v > 0 ? std::size_t(v - 1) : points.size() - std::size_t(-v);
        if(v > 0 && (!any_positive || i > max_index)) {
          any_positive = true;
          max_index = i;
          max_line = lines.line();
        }
        polygons.back().push_back(i);
      }
    } else if(std::find_if(std::begin(ignored), std::end(ignored),
                           [&](const char* w) { return s == w; }) == std::end(ignored))
      return defect_at(M::unreadable_file, lines.line(), "unknown OBJ statement " + quote_token(s));
  }
  if(any_positive && max_index >= points.size()) {
    std::ostringstream os;
    os << "a face uses vertex " << max_index + 1 << " but the file has " << points.size() << " vertices";
    return defect_at(M::index_out_of_range, max_line, os.str());
  }
  return Mesh_check{};
}

/// Checks a PLY file before CGAL's reader sees it: a complete header, known property types,
/// element counts and list lengths the file can hold, numbers where numbers are due, and
/// the property types CGAL's reader assumes (it dereferences a null pointer otherwise).
inline Mesh_check check_ply(const std::string& d)
{
  using M = Mesh_defect;
  struct Property { std::string name; int type = 0; int count_type = 0; bool list = false; };
  struct Element { std::string name; std::size_t count = 0; std::vector<Property> props; };
  // Types: 1 int8, 2 uint8, 3 int16, 4 uint16, 5 int32, 6 uint32, 7 float32, 8 float64.
  auto type_of = [](const std::string& t) {
    static const char* const names[][2] = {{"char", "int8"}, {"uchar", "uint8"}, {"short", "int16"},
      {"ushort", "uint16"}, {"int", "int32"}, {"uint", "uint32"}, {"float", "float32"}, {"double", "float64"}};
    for(int k = 0; k < 8; ++k)
      if(t == names[k][0] || t == names[k][1]) return k + 1;
    return 0;
  };
  auto size_of = [](int t) { return t <= 2 ? 1 : t <= 4 ? 2 : t <= 7 ? 4 : 8; };
  std::vector<Element> elements;
  int format = -1; // 0 ascii, 1 little, 2 big endian
  std::size_t pos = 0, line = 0;
  std::vector<std::string> tok;
  bool ended = false;
  while(pos < d.size() && !ended) {
    std::size_t e = d.find('\n', pos);
    if(e == std::string::npos) e = d.size();
    split_tokens(d, pos, e, tok);
    pos = e + 1;
    ++line;
    if(line == 1) {
      if(tok.empty() || tok[0] != "ply")
        return defect(M::unreadable_file, "the file does not start with the PLY magic 'ply'");
      continue;
    }
    if(line == 2) {
      if(tok.size() < 3 || tok[0] != "format")
        return defect_at(M::unreadable_file, line, "expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
      format = tok[1] == "ascii" ? 0 : tok[1] == "binary_little_endian" ? 1 : tok[1] == "binary_big_endian" ? 2 : -1;
      if(format < 0)
        return defect_at(M::unreadable_file, line, "unknown PLY format " + quote_token(tok[1]));
      continue;
    }
    if(tok.empty())
      return defect_at(M::unreadable_file, line, "empty line in the PLY header");
    if(tok[0] == "element") {
      long long n = 0;
      if(tok.size() < 3 || parse_integer(tok[2], n) != Integer::ok || n < 0 || n > INT_MAX)
        return defect_at(M::unreadable_file, line, "expected 'element NAME COUNT' with a count from 0 to 2^31-1");
      elements.push_back(Element{tok[1], std::size_t(n), {}});
    } else if(tok[0] == "property") {
      if(elements.empty())
        return defect_at(M::unreadable_file, line, "a property before any element");
      Property p;
      if(tok.size() >= 5 && tok[1] == "list") {
        p.list = true;
        p.count_type = type_of(tok[2]);
        p.type = type_of(tok[3]);
        p.name = tok[4];
        if(p.count_type == 0 || p.count_type >= 7 || p.type == 0)
          return defect_at(M::unreadable_file, line, "unsupported list property types " + quote_token(tok[2] + " " + tok[3]));
      } else if(tok.size() >= 3 && tok[1] != "list") {
        p.type = type_of(tok[1]);
        p.name = tok[2];
        if(p.type == 0)
          return defect_at(M::unreadable_file, line, "unknown property type " + quote_token(tok[1]));
      } else
        return defect_at(M::unreadable_file, line, "malformed property line");
      elements.back().props.push_back(p);
    } else if(tok[0] == "end_header")
      ended = true;
  }
  if(!ended)
    return defect(M::unreadable_file, "the PLY header has no end_header line (truncated?)");
  if(pos > d.size()) pos = d.size();
  const std::size_t rest = d.size() - pos;

  // The property types CGAL's reader casts to without a check.
  for(const Element& el : elements) {
    auto find = [&](const char* n) -> const Property* {
      for(const Property& p : el.props) if(p.name == n) return &p;
      return nullptr;
    };
    auto is_uchar = [&](const char* n) { const Property* p = find(n); return p && !p->list && p->type == 2; };
    const bool vertex = el.name == "vertex" || el.name == "vertices", face = el.name == "face" || el.name == "faces";
    if(vertex)
      for(const char* n : {"x", "y", "z"}) {
        const Property* p = find(n);
        if(!p || p->list || p->type < 7)
          return defect(M::unreadable_file, std::string("the PLY vertex coordinate '") + n +
                                              "' is missing or not of type float or double");
      }
    if(vertex || face) {
      const bool colours = (is_uchar("red") || is_uchar("r")) && (is_uchar("green") || is_uchar("g")) &&
                           (is_uchar("blue") || is_uchar("b"));
      if(colours)
        for(const char* n : is_uchar("red") ? std::vector<const char*>{"red", "green", "blue"}
                                            : std::vector<const char*>{"r", "g", "b"})
          if(find(n) && !is_uchar(n))
            return defect(M::unreadable_file, std::string("the PLY colour property '") + n + "' is not of type uchar");
    }
    if(el.name == "halfedge")
      for(const char* n : {"source", "target"}) {
        const Property* p = find(n);
        if(p && (p->list || p->type != 6))
          return defect(M::unreadable_file, std::string("the PLY halfedge property '") + n + "' is not of type uint");
      }
  }

  // Element counts against the bytes that follow the header.
  std::uint64_t need = 0;
  for(const Element& el : elements) {
    std::uint64_t item = 0;
    for(const Property& p : el.props)
      item += format == 0 ? 2 : std::uint64_t(size_of(p.list ? p.count_type : p.type));
    need += std::uint64_t(el.count) * (std::max<std::uint64_t>)(item, 1);
  }
  if(need > std::uint64_t(rest) + 1) {
    std::ostringstream os;
    os << "the PLY header declares";
    for(std::size_t i = 0; i < elements.size(); ++i)
      os << (i ? "," : "") << " " << elements[i].count << " " << elements[i].name;
    os << " but only " << rest << " bytes follow: the file is truncated or its header is corrupt";
    return defect(M::unreadable_file, os.str());
  }

  // Walk the body: every list length must fit in what is left.
  std::size_t tb = pos; // ascii token cursor
  auto next_token = [&](std::string& t) {
    while(tb < d.size() && std::isspace(static_cast<unsigned char>(d[tb]))) ++tb;
    const std::size_t b = tb;
    while(tb < d.size() && !std::isspace(static_cast<unsigned char>(d[tb]))) ++tb;
    t.assign(d, b, tb - b);
    return !t.empty();
  };
  auto read_binary = [&](int type, double& v) {
    const int n = size_of(type);
    if(d.size() - tb < std::size_t(n))
      return false;
    unsigned char b[8];
    for(int k = 0; k < n; ++k)
      b[k] = static_cast<unsigned char>(d[tb + (format == 2 ? n - 1 - k : k)]);
    tb += std::size_t(n);
    switch(type) {
      case 1: { std::int8_t x; std::memcpy(&x, b, 1); v = x; break; }
      case 2: v = b[0]; break;
      case 3: { std::int16_t x; std::memcpy(&x, b, 2); v = x; break; }
      case 4: { std::uint16_t x; std::memcpy(&x, b, 2); v = x; break; }
      case 5: { std::int32_t x; std::memcpy(&x, b, 4); v = x; break; }
      case 6: { std::uint32_t x; std::memcpy(&x, b, 4); v = x; break; }
      default: v = 0; break; // float values are not needed here (NaN is checked after reading)
    }
    return true;
  };
  std::string t;
  for(const Element& el : elements)
    for(std::size_t i = 0; i < el.count; ++i)
      for(const Property& p : el.props) {
        auto where = [&] {
          std::ostringstream os;
          os << "PLY element '" << el.name << "' " << i << " of " << el.count << ", property '" << p.name << "'";
          return os;
        };
        auto value = [&](int type, double& v) -> Mesh_check {
          if(format != 0) {
            if(!read_binary(type, v))
              return defect(M::unreadable_file, where().str() + ": the file ends here (truncated?)");
            return Mesh_check{};
          }
          if(!next_token(t))
            return defect(M::unreadable_file, where().str() + ": the file ends here (truncated?)");
          if(type >= 7) {
            const Number r = parse_real(t, v);
            if(r == Number::overflow)
              return defect(M::non_finite_coordinate, where().str() + ": " + quote_token(t) + " overflows to infinity");
            if(r != Number::ok)
              return defect(M::unreadable_file, where().str() + ": " + quote_token(t) + " " + number_problem(r));
            return Mesh_check{};
          }
          long long x = 0;
          static const long long lo[] = {0, -128, 0, -32768, 0, INT_MIN, 0};
          static const long long hi[] = {0, 127, 255, 32767, 65535, INT_MAX, 4294967295LL};
          if(parse_integer(t, x) != Integer::ok || x < lo[type] || x > hi[type])
            return defect(M::unreadable_file, where().str() + ": " + quote_token(t) + " is not an integer of the declared type");
          v = double(x);
          return Mesh_check{};
        };
        double v = 0;
        Mesh_check c = value(p.list ? p.count_type : p.type, v);
        if(!c)
          return c;
        if(!p.list)
          continue;
        const std::size_t left = d.size() - tb;
        if(v < 0 || v * (format == 0 ? 2 : size_of(p.type)) > double(left) + 1) {
          std::ostringstream os;
          os << where().str() << ": a list of " << (long long)v << " entries does not fit in the " << left
             << " bytes left (truncated or corrupt)";
          return defect(M::unreadable_file, os.str());
        }
        for(std::size_t k = 0; k < std::size_t(v); ++k) {
          double w = 0;
          c = value(p.type, w);
          if(!c)
            return c;
        }
      }
  return Mesh_check{};
}

inline std::string lowercase_extension(const std::string& filename)
{
  const std::size_t slash = filename.find_last_of("/\\");
  const std::size_t dot = filename.find_last_of('.');
  if(dot == std::string::npos || (slash != std::string::npos && dot < slash))
    return std::string();
  std::string e = filename.substr(dot + 1);
  for(char& c : e)
    c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

/// Reads a polygon soup from OFF, OBJ or PLY text or bytes, `extension` saying which.
template <class Point>
Mesh_check read_polygon_soup_checked(const std::string& data, const std::string& extension,
                                     std::vector<Point>& points,
                                     std::vector<std::vector<std::size_t> >& polygons)
{
  points.clear();
  polygons.clear();
  if(extension == "off")
    return parse_off(data, points, polygons);
  if(extension == "obj")
    return parse_obj(data, points, polygons);
  if(extension == "ply") {
    Mesh_check c = check_ply(data);
    if(!c)
      return c;
    std::istringstream in(data, std::ios::in | std::ios::binary);
    if(!CGAL::IO::read_PLY(in, points, polygons, CGAL::parameters::verbose(false)))
      return defect(Mesh_defect::unreadable_file, "CGAL's PLY reader rejects the file");
    return Mesh_check{};
  }
  return defect(Mesh_defect::unreadable_file,
                extension.empty() ? "the file name has no extension (expected .off, .obj or .ply)"
                                  : "unknown extension '." + extension + "' (expected .off, .obj or .ply)");
}

} // namespace internal

/// \ingroup PkgQuadMeshStructureIORef
/// Builds an all-quad mesh from a polygon soup in memory (the Python module's arrays, say)
/// with the checks and the repair of `read_quad_mesh()`: `pm` is cleared first, and on failure
/// left empty with the defect in the result. Vertex `i` and face `f` of the soup are vertex
/// `i` and face `f` of `pm` unless `repair_polygon_soup` removed isolated vertices or
/// duplicated vertices to orient the faces. Does not throw.
///
/// \tparam PointRange a random-access range of points of `pm`'s point type
/// \tparam PolygonRange a random-access range of ranges of vertex indices
/// \param points the vertices of the soup (changed only by the repair)
/// \param polygons the faces of the soup (changed only by the repair)
/// \param pm the mesh to build
/// \param np optional named parameters: `repair_polygon_soup`, as for `read_quad_mesh()`
template <class PointRange, class PolygonRange, class PolygonMesh, class NamedParameters = parameters::Default>
Mesh_check polygon_soup_to_quad_mesh(PointRange& points, PolygonRange& polygons, PolygonMesh& pm,
                                     const NamedParameters& np = parameters::default_values())
{
  const bool repair = CGAL::parameters::choose_parameter(
    CGAL::parameters::get_parameter(np, CGAL::internal_np::repair_polygon_soup), false);
  clear(pm);
  Mesh_check c;
  try {
    c = check_quad_polygon_soup(points, polygons, repair);
    if(c && repair) {
      CGAL::Polygon_mesh_processing::remove_isolated_points_in_polygon_soup(points, polygons);
      if(!CGAL::Polygon_mesh_processing::orient_polygon_soup(points, polygons))
        c = internal::defect(Mesh_defect::inconsistent_orientation,
                             "the faces cannot be oriented consistently (non-orientable surface)");
      else
        c = check_quad_polygon_soup(points, polygons, false);
    }
    if(c && !CGAL::Polygon_mesh_processing::is_polygon_soup_a_polygon_mesh(polygons))
      c = internal::defect(Mesh_defect::invalid_halfedge_structure,
                           "the faces do not form an oriented manifold surface");
    if(c) {
      CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, polygons, pm);
      if(!CGAL::is_valid_polygon_mesh(pm))
        c = internal::defect(Mesh_defect::invalid_halfedge_structure,
                             "the halfedge structure built from the faces is not valid");
    }
  } catch(const std::bad_alloc&) {
    c = internal::defect(Mesh_defect::unreadable_file, "not enough memory to build the mesh");
  } catch(const std::exception& e) {
    c = internal::defect(Mesh_defect::unreadable_file, std::string("cannot build the mesh: ") + e.what());
  }
  if(!c) {
    clear(pm);
    c.message = internal::one_line(c.message);
  }
  return c;
}

/// \ingroup PkgQuadMeshStructureIORef
/// Reads an all-quad mesh from an OFF (ASCII or binary), OBJ or PLY (ASCII or binary) file,
/// by extension (case-insensitive), into `pm`, which is cleared first. On failure `pm` is
/// left empty and the result says why in one line: the defect, and for a parse error the
/// line or element where it is. The reader never allocates more than the file's size
/// justifies (absurd header counts are reported, not allocated) and does not throw.
///
/// Text coordinates `nan` and `inf` are parse errors (`unreadable_file`), as they are for
/// CGAL's parsers; numbers that overflow to infinity (`1e999`) and NaN or infinite binary
/// floats are `non_finite_coordinate`. Out-of-range or negative indices are
/// `index_out_of_range`.
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{repair_polygon_soup}
///     \cgalParamDescription{whether inconsistent face orientation and isolated vertices are repaired
///       (with `CGAL::Polygon_mesh_processing::orient_polygon_soup()` and
///       `remove_isolated_points_in_polygon_soup()`) instead of reported}
///     \cgalParamType{Boolean}
///     \cgalParamDefault{`false`}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
template <class PolygonMesh, class NamedParameters = parameters::Default>
Mesh_check read_quad_mesh(const std::string& filename, PolygonMesh& pm,
                          const NamedParameters& np = parameters::default_values())
{
  typedef typename boost::property_traits<typename boost::property_map<
    PolygonMesh, CGAL::vertex_point_t>::type>::value_type Point;
  const bool repair = CGAL::parameters::choose_parameter(
    CGAL::parameters::get_parameter(np, CGAL::internal_np::repair_polygon_soup), false);
  clear(pm);
  auto fail = [&](Mesh_check c) {
    clear(pm);
    c.message = internal::one_line(c.message);
    return c;
  };
  const std::string name = internal::one_line(filename);
  std::string data;
  {
    std::ifstream in(filename, std::ios::binary);
    if(!in)
      return fail(internal::defect(Mesh_defect::unreadable_file, "cannot open '" + name + "'"));
    data.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if(in.bad())
      return fail(internal::defect(Mesh_defect::unreadable_file, "cannot read '" + name + "'"));
  }
  if(data.empty())
    return fail(internal::defect(Mesh_defect::unreadable_file, "'" + name + "' is an empty file"));
  std::vector<Point> points;
  std::vector<std::vector<std::size_t> > polygons;
  Mesh_check c;
  try {
    c = internal::read_polygon_soup_checked(data, internal::lowercase_extension(filename), points, polygons);
    std::string().swap(data);
  } catch(const std::bad_alloc&) {
    c = internal::defect(Mesh_defect::unreadable_file, "not enough memory to read the file");
  } catch(const std::exception& e) {
    c = internal::defect(Mesh_defect::unreadable_file, std::string("cannot read the file: ") + e.what());
  }
  if(c)
    c = polygon_soup_to_quad_mesh(points, polygons, pm, np);
  if(!c)
    return fail(c);
  return c;
}

} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
