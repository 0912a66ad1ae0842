// restricted -- CGAL reference harness for powerpack's restricted power diagram
// (each site's power cell intersected with a polygon domain).
//
//   restricted SHAPE.json POINTS.pts [-o OUT] [--stats]
//
// SHAPE.json is the shape JSON of DESIGN.md: {"name", "outer": [[x, y], ..],
// "holes": [[[x, y], ..], ..]} (other keys ignored; a closing vertex equal to the
// first is dropped; rings are reoriented to outer CCW, holes CW). POINTS.pts is
// the weighted-points format ("x y w" per line, '#' comments, blank lines
// ignored; index = 0-based order of the point lines), as for reference/rt2.
//
// Method (independent of powerpack's Sutherland-Hodgman clipper):
//   1. Deduplicate exactly as reference/cgal/rt2.cpp does (for equal (x, y) only
//      the heaviest point is inserted, ties to the smallest index; the others are
//      reported with area 0), then build CGAL::Regular_triangulation_2 over Epick
//      (exact predicates) with vertex info = input index. Hidden sites get area 0.
//   2. For every vertex i, its power cell is built EXACTLY (Epeck: lazy exact
//      rationals from the input doubles): a box strictly containing the domain is
//      clipped by the closed half-plane
//          2 (pj - pi) . x <= |pj|^2 - |pi|^2 - (wj - wi)
//      of every triangulation neighbour j (finite edges; works in dimension 1 and
//      0 too). Cells of the neighbours are the whole story: the triangulation is
//      regular, so other sites' half-planes are redundant.
//   3. The cell polygon is intersected with the domain (a Polygon_with_holes_2 on
//      Epeck) by Boolean_set_operations_2 (CGAL::intersection); the area of the
//      result (outer boundaries minus holes) is exact and printed rounded to a double.
//
// Output:
//   n_input N
//   domain_area A
//   then N lines "i area" (i = 0..N-1; area 0 for hidden sites, duplicates and
//   cells that miss the domain or have zero area). Doubles as %.17g.
//
// --stats prints to stderr: dimension, vertices, hidden, cells_in_domain (cells
// with positive area), and partition_exact (1 iff the exact cell areas sum
// exactly to the exact domain area -- they must, since closed cells overlap only
// on their boundaries; regen_restricted.sh fails otherwise), and seconds.
// Exit status: 0 ok, 1 bad input / usage, 2 internal check failed.

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_with_holes_2.h>
#include <CGAL/Regular_triangulation_2.h>
#include <CGAL/Regular_triangulation_face_base_2.h>
#include <CGAL/Regular_triangulation_vertex_base_2.h>
#include <CGAL/Triangulation_data_structure_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <list>
#include <string>
#include <utility>
#include <vector>

namespace {

// The triangulation: exact predicates are enough (it is purely combinatorial).
typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Regular_triangulation_vertex_base_2<K> Vbase;
typedef CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, K, Vbase> Vb;
typedef CGAL::Regular_triangulation_face_base_2<K> Fb;
typedef CGAL::Triangulation_data_structure_2<Vb, Fb> Tds;
typedef CGAL::Regular_triangulation_2<K, Tds> RT;
typedef K::Point_2 Point;
typedef K::Weighted_point_2 WPoint;

// Cells and the domain: exact constructions.
typedef CGAL::Exact_predicates_exact_constructions_kernel EK;
typedef EK::FT FT;
typedef EK::Point_2 EPoint;
typedef CGAL::Polygon_2<EK> EPolygon;
typedef CGAL::Polygon_with_holes_2<EK> EPolygonWithHoles;

[[noreturn]] void die(const std::string& msg) {
  std::fprintf(stderr, "restricted: error: %s\n", msg.c_str());
  std::exit(1);
}

std::string read_file(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) die("cannot open " + path + ": " + std::strerror(errno));
  std::string out;
  char buf[1 << 16];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
  if (std::ferror(f)) die("read error on " + path);
  std::fclose(f);
  return out;
}

bool parse_double(const std::string& tok, double& v) {
  if (tok.empty()) return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtod(tok.c_str(), &end);
  return end == tok.c_str() + tok.size() && std::isfinite(v);
}

// ---------------------------------------------------------------------------
// A small JSON reader: enough for the shape layout (objects, arrays, numbers,
// strings with simple escapes, true/false/null). Only "outer" and "holes" of the
// top-level object are kept.

struct Ring {
  std::vector<double> x, y;
};

class Json {
 public:
  Json(const std::string& text, const std::string& name) : s_(text), name_(name) {}

  void parse_shape(Ring& outer, std::vector<Ring>& holes) {
    ws();
    expect('{');
    bool have_outer = false;
    ws();
    if (peek() == '}') fail("no \"outer\" key");
    for (;;) {
      ws();
      std::string key = string();
      ws();
      expect(':');
      ws();
      if (key == "outer") {
        outer = ring();
        have_outer = true;
      } else if (key == "holes") {
        holes.clear();
        expect('[');
        ws();
        if (peek() == ']') {
          ++p_;
        } else {
          for (;;) {
            ws();
            holes.push_back(ring());
            ws();
            if (peek() == ',') {
              ++p_;
              continue;
            }
            expect(']');
            break;
          }
        }
      } else {
        skip_value();
      }
      ws();
      if (peek() == ',') {
        ++p_;
        continue;
      }
      expect('}');
      break;
    }
    if (!have_outer) fail("no \"outer\" key");
  }

 private:
  const std::string& s_;
  std::string name_;
  size_t p_ = 0;

  [[noreturn]] void fail(const std::string& what) {
    die(name_ + ": JSON at byte " + std::to_string(p_) + ": " + what);
  }
  char peek() const { return p_ < s_.size() ? s_[p_] : '\0'; }
  void ws() {
    while (p_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[p_]))) ++p_;
  }
  void expect(char c) {
    if (peek() != c) fail(std::string("expected '") + c + "'");
    ++p_;
  }
  std::string string() {
    expect('"');
    std::string out;
    while (p_ < s_.size() && s_[p_] != '"') {
      if (s_[p_] == '\\') {
        ++p_;
        if (p_ >= s_.size()) break;
        if (s_[p_] == 'u') p_ += 4;  // keys we care about are ASCII
        else out += s_[p_];
        ++p_;
      } else {
        out += s_[p_++];
      }
    }
    expect('"');
    return out;
  }
  double number() {
    size_t b = p_;
    while (p_ < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[p_])) || s_[p_] == '-' ||
                              s_[p_] == '+' || s_[p_] == '.' || s_[p_] == 'e' || s_[p_] == 'E'))
      ++p_;
    double v;
    if (!parse_double(s_.substr(b, p_ - b), v)) {
      p_ = b;
      fail("expected a finite number");
    }
    return v;
  }
  Ring ring() {
    Ring r;
    expect('[');
    ws();
    if (peek() == ']') {
      ++p_;
      return r;
    }
    for (;;) {
      ws();
      expect('[');
      ws();
      r.x.push_back(number());
      ws();
      expect(',');
      ws();
      r.y.push_back(number());
      ws();
      expect(']');
      ws();
      if (peek() == ',') {
        ++p_;
        continue;
      }
      expect(']');
      return r;
    }
  }
  void skip_value() {
    ws();
    char c = peek();
    if (c == '"') {
      string();
    } else if (c == '{' || c == '[') {
      char close = c == '{' ? '}' : ']';
      ++p_;
      ws();
      if (peek() == close) {
        ++p_;
        return;
      }
      for (;;) {
        ws();
        if (c == '{') {
          string();
          ws();
          expect(':');
        }
        skip_value();
        ws();
        if (peek() == ',') {
          ++p_;
          continue;
        }
        expect(close);
        return;
      }
    } else if (s_.compare(p_, 4, "true") == 0 || s_.compare(p_, 4, "null") == 0) {
      p_ += 4;
    } else if (s_.compare(p_, 5, "false") == 0) {
      p_ += 5;
    } else {
      number();
    }
  }
};

// ---------------------------------------------------------------------------
// Weighted points, as in rt2.cpp.

struct Input {
  std::vector<double> x, y, w;
};

Input parse_points(const std::string& text, const std::string& name) {
  Input in;
  size_t pos = 0, lineno = 0;
  while (pos <= text.size()) {
    size_t eol = text.find('\n', pos);
    if (eol == std::string::npos) eol = text.size();
    ++lineno;
    std::string line = text.substr(pos, eol - pos);
    size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::vector<std::string> tok;
    size_t k = 0;
    while (k < line.size()) {
      while (k < line.size() && std::isspace(static_cast<unsigned char>(line[k]))) ++k;
      if (k >= line.size()) break;
      size_t b = k;
      while (k < line.size() && !std::isspace(static_cast<unsigned char>(line[k]))) ++k;
      tok.push_back(line.substr(b, k - b));
    }
    if (!tok.empty()) {
      if (tok.size() != 3)
        die(name + ":" + std::to_string(lineno) + ": expected 3 numbers \"x y w\", found " +
            std::to_string(tok.size()) + " fields");
      double v[3];
      for (int j = 0; j < 3; ++j)
        if (!parse_double(tok[j], v[j]))
          die(name + ":" + std::to_string(lineno) + ": not a finite number: \"" + tok[j] + "\"");
      in.x.push_back(v[0]);
      in.y.push_back(v[1]);
      in.w.push_back(v[2]);
    }
    pos = eol + 1;
  }
  return in;
}

// ---------------------------------------------------------------------------

EPolygon ring_polygon(const Ring& r, bool want_ccw, const std::string& what) {
  std::vector<EPoint> pts;
  for (size_t k = 0; k < r.x.size(); ++k) pts.emplace_back(r.x[k], r.y[k]);
  if (pts.size() >= 2 && pts.front() == pts.back()) pts.pop_back();
  EPolygon p(pts.begin(), pts.end());
  if (p.size() < 3) die(what + " has fewer than 3 vertices");
  if (!p.is_simple()) die(what + " is not simple");
  if (p.orientation() == CGAL::COLLINEAR) die(what + " has zero area");
  if ((p.orientation() == CGAL::COUNTERCLOCKWISE) != want_ccw) p.reverse_orientation();
  return p;
}

// Keeps the part of the convex polygon `poly` where a x + b y <= c (closed).
// Exact: signs of Epeck expressions; crossing points are exact rationals.
std::vector<EPoint> clip(const std::vector<EPoint>& poly, const FT& a, const FT& b, const FT& c) {
  const size_t n = poly.size();
  std::vector<FT> f(n);
  std::vector<CGAL::Sign> s(n);
  bool any_out = false;
  for (size_t k = 0; k < n; ++k) {
    f[k] = a * poly[k].x() + b * poly[k].y() - c;
    s[k] = CGAL::sign(f[k]);
    if (s[k] == CGAL::POSITIVE) any_out = true;
  }
  if (!any_out) return poly;
  std::vector<EPoint> out;
  out.reserve(n + 1);
  for (size_t k = 0; k < n; ++k) {
    size_t m = (k + 1) % n;
    if (s[k] != CGAL::POSITIVE) out.push_back(poly[k]);
    if ((s[k] == CGAL::NEGATIVE && s[m] == CGAL::POSITIVE) ||
        (s[k] == CGAL::POSITIVE && s[m] == CGAL::NEGATIVE)) {
      FT t = f[k] / (f[k] - f[m]);
      const EPoint& p = poly[k];
      const EPoint& q = poly[m];
      out.emplace_back(p.x() + t * (q.x() - p.x()), p.y() + t * (q.y() - p.y()));
    }
  }
  return out;
}

// Exact area of the union of the polygons with holes in `parts`.
FT area_of(const std::list<EPolygonWithHoles>& parts) {
  FT a = 0;
  for (const auto& pwh : parts) {
    a += pwh.outer_boundary().area();
    for (auto h = pwh.holes_begin(); h != pwh.holes_end(); ++h) a += h->area();  // CW: < 0
  }
  return a;
}

void append_double(std::string& s, double v) {
  char buf[40];
  if (v == 0) v = 0;  // no "-0"
  std::snprintf(buf, sizeof buf, "%.17g", v);
  s += buf;
}

}  // namespace

int main(int argc, char** argv) {
  std::string shape_path, pts_path, out_path = "-";
  bool want_stats = false;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "-o" || a == "--output") {
      if (i + 1 >= argc) die("-o needs a file name");
      out_path = argv[++i];
    } else if (a == "--stats") {
      want_stats = true;
    } else if (a == "-h" || a == "--help") {
      std::printf("usage: restricted SHAPE.json POINTS.pts [-o OUT] [--stats]\n");
      return 0;
    } else if (!a.empty() && a[0] == '-') {
      die("unknown option " + a);
    } else if (shape_path.empty()) {
      shape_path = a;
    } else if (pts_path.empty()) {
      pts_path = a;
    } else {
      die("too many arguments");
    }
  }
  if (pts_path.empty()) die("usage: restricted SHAPE.json POINTS.pts [-o OUT] [--stats]");
  auto t0 = std::chrono::steady_clock::now();

  // Domain.
  Ring outer_ring;
  std::vector<Ring> hole_rings;
  {
    std::string text = read_file(shape_path);
    Json(text, shape_path).parse_shape(outer_ring, hole_rings);
  }
  EPolygonWithHoles domain(ring_polygon(outer_ring, true, "outer ring"));
  for (size_t h = 0; h < hole_rings.size(); ++h)
    domain.add_hole(ring_polygon(hole_rings[h], false, "hole " + std::to_string(h)));
  {
    CGAL::Gps_segment_traits_2<EK> traits;
    if (!CGAL::is_valid_polygon_with_holes(domain, traits)) die("the domain is not a valid polygon with holes");
  }
  FT domain_area = domain.outer_boundary().area();
  for (auto h = domain.holes_begin(); h != domain.holes_end(); ++h) domain_area += h->area();
  // Bounding box of the domain, and a box strictly containing it (exact: the
  // margin only needs to be positive).
  double xmin = outer_ring.x[0], xmax = xmin, ymin = outer_ring.y[0], ymax = ymin;
  for (size_t k = 0; k < outer_ring.x.size(); ++k) {
    xmin = std::min(xmin, outer_ring.x[k]);
    xmax = std::max(xmax, outer_ring.x[k]);
    ymin = std::min(ymin, outer_ring.y[k]);
    ymax = std::max(ymax, outer_ring.y[k]);
  }
  const FT margin = FT(std::max(xmax - xmin, ymax - ymin)) + FT(1);
  const FT bx0 = FT(xmin) - margin, bx1 = FT(xmax) + margin;
  const FT by0 = FT(ymin) - margin, by1 = FT(ymax) + margin;
  const std::vector<EPoint> box = {EPoint(bx0, by0), EPoint(bx1, by0), EPoint(bx1, by1),
                                   EPoint(bx0, by1)};

  // Sites, deduplicated as in rt2.cpp.
  Input in = parse_points(read_file(pts_path), pts_path);
  const std::uint32_t n = static_cast<std::uint32_t>(in.x.size());
  std::vector<std::uint32_t> ord(n);
  for (std::uint32_t i = 0; i < n; ++i) ord[i] = i;
  std::sort(ord.begin(), ord.end(), [&](std::uint32_t a, std::uint32_t b) {
    if (in.x[a] != in.x[b]) return in.x[a] < in.x[b];
    if (in.y[a] != in.y[b]) return in.y[a] < in.y[b];
    if (in.w[a] != in.w[b]) return in.w[a] > in.w[b];
    return a < b;
  });
  std::vector<std::uint32_t> keep;
  for (std::uint32_t k = 0; k < n; ++k) {
    std::uint32_t i = ord[k];
    if (k > 0 && in.x[ord[k - 1]] == in.x[i] && in.y[ord[k - 1]] == in.y[i]) continue;
    keep.push_back(i);
  }
  std::sort(keep.begin(), keep.end());
  std::vector<std::pair<WPoint, std::uint32_t>> pts;
  for (std::uint32_t i : keep) pts.emplace_back(WPoint(Point(in.x[i], in.y[i]), in.w[i]), i);
  RT rt;
  rt.insert(pts.begin(), pts.end());

  // Neighbours of every vertex, from the finite edges (dimension 1 or 2).
  std::vector<std::vector<std::uint32_t>> nbrs(n);
  std::vector<char> is_vertex(n, 0);
  for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v) {
    if (v->info() >= n || is_vertex[v->info()]) {
      std::fprintf(stderr, "restricted: internal error: bad vertex info %u\n", v->info());
      return 2;
    }
    is_vertex[v->info()] = 1;
  }
  if (rt.dimension() >= 1) {
    for (auto e = rt.finite_edges_begin(); e != rt.finite_edges_end(); ++e) {
      std::uint32_t a = e->first->vertex(RT::cw(e->second))->info();
      std::uint32_t b = e->first->vertex(RT::ccw(e->second))->info();
      nbrs[a].push_back(b);
      nbrs[b].push_back(a);
    }
  }

  // Cells.
  std::vector<double> area(n, 0.0);
  FT total = 0;
  std::size_t in_domain = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (!is_vertex[i]) continue;
    const FT xi(in.x[i]), yi(in.y[i]), wi(in.w[i]);
    const FT pi2 = xi * xi + yi * yi;
    std::vector<EPoint> cell = box;
    for (std::uint32_t j : nbrs[i]) {
      const FT xj(in.x[j]), yj(in.y[j]), wj(in.w[j]);
      const FT a = 2 * (xj - xi), b = 2 * (yj - yi);
      const FT c = xj * xj + yj * yj - pi2 - (wj - wi);
      cell = clip(cell, a, b, c);
      if (cell.size() < 3) break;
    }
    if (cell.size() < 3) continue;
    EPolygon poly(cell.begin(), cell.end());
    if (CGAL::sign(poly.area()) != CGAL::POSITIVE) continue;  // zero-area cell
    // Drop collinear vertices (left by clipping at vertices on a bisector); the
    // polygon stays the same set and is strictly convex, which Boolean ops like.
    {
      std::vector<EPoint> strict;
      const size_t m = cell.size();
      for (size_t k = 0; k < m; ++k)
        if (CGAL::orientation(cell[(k + m - 1) % m], cell[k], cell[(k + 1) % m]) != CGAL::COLLINEAR)
          strict.push_back(cell[k]);
      poly = EPolygon(strict.begin(), strict.end());
    }
    std::list<EPolygonWithHoles> parts;
    CGAL::intersection(poly, domain, std::back_inserter(parts));
    FT a = area_of(parts);
    if (CGAL::sign(a) == CGAL::POSITIVE) {
      ++in_domain;
      total += a;
      area[i] = CGAL::to_double(CGAL::exact(a));
    }
  }
  const bool partition_exact = total == domain_area;

  std::string out;
  out += "n_input " + std::to_string(n) + "\ndomain_area ";
  append_double(out, CGAL::to_double(CGAL::exact(domain_area)));
  out += '\n';
  for (std::uint32_t i = 0; i < n; ++i) {
    out += std::to_string(i);
    out += ' ';
    append_double(out, area[i]);
    out += '\n';
  }
  {
    std::FILE* f = out_path == "-" ? stdout : std::fopen(out_path.c_str(), "wb");
    if (!f) die("cannot open " + out_path + " for writing: " + std::strerror(errno));
    if (std::fwrite(out.data(), 1, out.size(), f) != out.size() || std::fflush(f) != 0)
      die("write error on " + out_path);
    if (f != stdout) std::fclose(f);
  }
  if (want_stats) {
    std::size_t nv = 0;
    for (std::uint32_t i = 0; i < n; ++i) nv += is_vertex[i];
    std::fprintf(stderr, "dimension %d\nvertices %zu\nhidden %zu\ncells_in_domain %zu\n",
                 rt.dimension(), nv, std::size_t(n) - nv, in_domain);
    std::fprintf(stderr, "partition_exact %d\nseconds %.3f\n", partition_exact ? 1 : 0,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return partition_exact ? 0 : 2;
}
