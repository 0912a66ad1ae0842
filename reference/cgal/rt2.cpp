// rt2 -- CGAL reference harness for powerpack's regular triangulation.
//
// Reads weighted points ("x y w" per line, '#' starts a comment that runs to
// the end of the line, blank lines ignored; index = 0-based order of the point
// lines), builds CGAL::Regular_triangulation_2 over
// Exact_predicates_inexact_constructions_kernel with vertex info = input index
// (range insert of (Weighted_point, index) pairs, so CGAL spatially sorts), and
// writes powerpack's triangulation text format:
//
//   n_input N / dimension D / vertices K + K lines / hidden H + H lines /
//   faces F + F lines "a b c" (CCW, smallest index first, sorted; F = 0 if D < 2)
//
// DUPLICATES -- what CGAL 5.5.1 does and what this harness does instead.
//   CGAL (Regular_triangulation_2::insert, locate type VERTEX) compares the new
//   point with the vertex at the same (x, y) by weight:
//     * new weight smaller  -> the new point becomes a hidden vertex;
//     * new weight larger   -> the old vertex is hidden, the new one replaces it;
//     * equal weight (exact duplicate) -> NO new vertex is created at all: insert
//       returns the existing vertex, and the range insert-with-info then
//       OVERWRITES that vertex's info with the duplicate's index.
//   Because the range insert spatially sorts first, "the duplicate inserted
//   last" is neither the first nor the last input index, so for exact
//   duplicates the surviving index is arbitrary (and the duplicate is not even
//   counted as hidden). For same-(x, y)-different-weight the heaviest survives,
//   as in our convention, but ties among the heaviest are again arbitrary.
//   This harness therefore deduplicates BEFORE inserting: for every group of
//   points with equal (x, y) (compared as doubles, so -0.0 == 0.0) it inserts only
//   the point with the largest weight, ties broken by the smallest input index,
//   and reports every other member of the group as hidden. That is exactly the
//   powerpack convention (exact duplicates keep the first index; same position,
//   different weights keep the heaviest, ties the first). `--raw` skips the
//   deduplication and shows what CGAL itself would report.
//
// DEGENERACIES. CGAL resolves zero power tests with a symbolic perturbation
// that ranks points lexicographically by (x, y) -- not by input index -- so in
// degenerate inputs (cocircular grids, ...) its faces can legitimately differ
// from powerpack's. Sites whose power cell is non-empty but of zero area
// ("borderline") could be kept or hidden by a valid perturbation scheme. CGAL
// keeps them: on a convex-hull edge and in dimension 1 its tests are not
// perturbed and a zero result means "insert"; inside a face the perturbation
// also keeps the point (it cannot be the lexicographic maximum of the face).
// Only on an interior edge, or when a later insertion makes an existing vertex
// borderline, could the perturbation hide one; in 6000 random degenerate
// small-integer inputs that never happened (borderline_hidden was always 0).
// `--degeneracy` counts these situations exactly (see report_degeneracy).
//
// Usage: rt2 [FILE|-] [-o OUT] [--time] [--degeneracy] [--validate] [--raw]
//   --time        stderr: cgal_build_seconds (CGAL range insert only),
//                 dedupe_seconds, peak_rss_kb (VmHWM of this process)
//   --degeneracy  stderr: flat_edges, borderline_vertices, borderline_hidden,
//                 general_position (1 iff all three are 0: triangulation and
//                 hidden set are then unique)
//   --validate    run CGAL's is_valid() and internal count checks; exit 2 on failure
//   --raw         insert every point (no deduplication), CGAL's own info handling
// Exit status: 0 ok, 1 bad input / usage, 2 validation failure.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_2.h>
#include <CGAL/Regular_triangulation_face_base_2.h>
#include <CGAL/Regular_triangulation_vertex_base_2.h>
#include <CGAL/Triangulation_data_structure_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

namespace {

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Regular_triangulation_vertex_base_2<K> Vbase;
typedef CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, K, Vbase> Vb;
typedef CGAL::Regular_triangulation_face_base_2<K> Fb;
typedef CGAL::Triangulation_data_structure_2<Vb, Fb> Tds;
typedef CGAL::Regular_triangulation_2<K, Tds> RT;
typedef K::Point_2 Point;
typedef K::Weighted_point_2 WPoint;
typedef RT::Vertex_handle Vertex_handle;
typedef RT::Face_handle Face_handle;

struct Input {
  std::vector<double> x, y, w;
};

[[noreturn]] void die(const std::string& msg) {
  std::fprintf(stderr, "rt2: error: %s\n", msg.c_str());
  std::exit(1);
}

bool read_all(std::FILE* f, std::string& out) {
  char buf[1 << 16];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
  return !std::ferror(f);
}

// Parses one whitespace-delimited token [b, e) as a finite double.
bool parse_double(const char* b, const char* e, double& v) {
  std::string tok(b, e);  // strtod needs a terminated string
  char* end = nullptr;
  errno = 0;
  v = std::strtod(tok.c_str(), &end);
  if (end != tok.c_str() + tok.size() || tok.empty()) return false;
  // ERANGE on underflow still yields the correctly rounded (subnormal or zero)
  // value, which we accept; overflow yields +-inf, rejected by isfinite.
  return std::isfinite(v);
}

Input parse_input(const std::string& text, const std::string& name) {
  Input in;
  size_t pos = 0, lineno = 0;
  const size_t n = text.size();
  while (pos < n) {
    const char* line = text.data() + pos;
    const char* nl = static_cast<const char*>(std::memchr(line, '\n', n - pos));
    const size_t eol = nl ? size_t(nl - text.data()) : n;
    ++lineno;
    // Search for '#' within this line only (searching the rest of the text
    // would make parsing quadratic).
    const char* hash = static_cast<const char*>(std::memchr(line, '#', eol - pos));
    const char* p = line;
    const char* q = hash ? hash : text.data() + eol;
    const char* tb[4];
    const char* te[4];
    int ntok = 0;
    while (p < q) {
      while (p < q && std::isspace(static_cast<unsigned char>(*p))) ++p;
      if (p >= q) break;
      const char* s = p;
      while (p < q && !std::isspace(static_cast<unsigned char>(*p))) ++p;
      if (ntok < 4) {
        tb[ntok] = s;
        te[ntok] = p;
      }
      ++ntok;
    }
    if (ntok != 0) {
      if (ntok != 3)
        die(name + ":" + std::to_string(lineno) + ": expected 3 numbers \"x y w\", found " +
            std::to_string(ntok) + " fields");
      double v[3];
      static const char* what[3] = {"x", "y", "w"};
      for (int k = 0; k < 3; ++k)
        if (!parse_double(tb[k], te[k], v[k]))
          die(name + ":" + std::to_string(lineno) + ": " + what[k] + " is not a finite number: \"" +
              std::string(tb[k], te[k]) + "\"");
      in.x.push_back(v[0]);
      in.y.push_back(v[1]);
      in.w.push_back(v[2]);
      if (in.x.size() > 0xFFFFFFF0u) die("too many points");
    }
    pos = eol + 1;
  }
  return in;
}

long peak_rss_kb() {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (!f) return -1;
  char line[256];
  long kb = -1;
  while (std::fgets(line, sizeof line, f))
    if (std::strncmp(line, "VmHWM:", 6) == 0) kb = std::strtol(line + 6, nullptr, 10);
  std::fclose(f);
  return kb;
}

void append_uint(std::string& s, std::uint64_t v) {
  char buf[24];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

// Exact degeneracy census of the final triangulation (unperturbed predicates).
//  flat_edges: finite edges between two finite faces whose 4 points are
//    co-power-circular (the edge could be flipped: triangulation not unique).
//  borderline_vertices: vertices whose power cell has zero area (could be hidden).
//  borderline_hidden: hidden sites whose power cell is a single point or segment
//    (power test against the face containing them is exactly zero: could be kept).
struct Degeneracy {
  long flat_edges = 0, borderline_vertices = 0, borderline_hidden = 0;
};

Degeneracy report_degeneracy(const RT& rt) {
  Degeneracy d;
  auto power4 = rt.geom_traits().power_side_of_oriented_power_circle_2_object();
  auto orient = rt.geom_traits().orientation_2_object();
  auto cmpxy = rt.geom_traits().compare_xy_2_object();
  if (rt.dimension() == 2) {
    // Flat edges.
    for (auto e = rt.finite_edges_begin(); e != rt.finite_edges_end(); ++e) {
      Face_handle f = e->first, g = f->neighbor(e->second);
      if (rt.is_infinite(f) || rt.is_infinite(g)) continue;
      const WPoint& opp = g->vertex(g->index(f))->point();
      if (power4(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point(), opp) ==
          CGAL::ON_ORIENTED_BOUNDARY)
        ++d.flat_edges;
    }
    // Borderline vertices.
    for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v) {
      Vertex_handle vh = v;
      bool on_hull = false;
      std::vector<Vertex_handle> hull_nb;
      int nonflat = 0;
      auto fc = rt.incident_faces(vh), fdone = fc;
      do {
        if (rt.is_infinite(fc)) {
          on_hull = true;
          int i = fc->index(vh);
          // The finite neighbour of vh in this infinite face is a hull neighbour.
          for (int k = 1; k <= 2; ++k) {
            Vertex_handle u = fc->vertex((i + k) % 3);
            if (!rt.is_infinite(u)) hull_nb.push_back(u);
          }
        } else {
          // Count the edge vh--vertex(ccw(i)) (it is opposite vertex(cw(i))): going
          // once around vh visits every incident edge exactly once this way.
          int i = fc->index(vh);
          Face_handle g = fc->neighbor(RT::cw(i));
          if (rt.is_infinite(g)) continue;  // hull edge, handled below
          const WPoint& opp = g->vertex(g->index(fc))->point();
          if (power4(fc->vertex(0)->point(), fc->vertex(1)->point(), fc->vertex(2)->point(),
                     opp) != CGAL::ON_ORIENTED_BOUNDARY)
            ++nonflat;
        }
      } while (++fc != fdone);
      bool borderline;
      if (on_hull) {
        std::sort(hull_nb.begin(), hull_nb.end());
        hull_nb.erase(std::unique(hull_nb.begin(), hull_nb.end()), hull_nb.end());
        borderline = false;
        if (hull_nb.size() == 2 &&
            orient(hull_nb[0]->point().point(), vh->point().point(), hull_nb[1]->point().point()) == CGAL::COLLINEAR)
          borderline = power4(hull_nb[0]->point(), hull_nb[1]->point(), vh->point()) ==
                       CGAL::ON_ORIENTED_BOUNDARY;
      } else {
        borderline = nonflat <= 2;
      }
      if (borderline) ++d.borderline_vertices;
    }
    // Borderline hidden sites.
    for (auto h = rt.hidden_vertices_begin(); h != rt.hidden_vertices_end(); ++h) {
      RT::Locate_type lt;
      int li;
      Face_handle f = rt.locate(h->point(), lt, li);
      if (lt == RT::VERTEX) continue;  // same position as a vertex (only with --raw)
      if (rt.is_infinite(f)) f = f->neighbor(f->index(rt.infinite_vertex()));
      if (power4(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point(),
                 h->point()) == CGAL::ON_ORIENTED_BOUNDARY)
        ++d.borderline_hidden;
    }
  } else if (rt.dimension() == 1) {
    std::vector<Vertex_handle> vs;
    for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v) vs.push_back(v);
    auto less = [&](Vertex_handle a, Vertex_handle b) {
      return cmpxy(a->point().point(), b->point().point()) == CGAL::SMALLER;
    };
    std::sort(vs.begin(), vs.end(), less);
    for (size_t k = 1; k + 1 < vs.size(); ++k)
      if (power4(vs[k - 1]->point(), vs[k + 1]->point(), vs[k]->point()) ==
          CGAL::ON_ORIENTED_BOUNDARY)
        ++d.borderline_vertices;
    for (auto h = rt.hidden_vertices_begin(); h != rt.hidden_vertices_end(); ++h) {
      auto it = std::lower_bound(vs.begin(), vs.end(), Vertex_handle(h), less);
      if (it == vs.begin() || it == vs.end()) continue;  // cannot happen for a hidden site
      if (cmpxy((*it)->point().point(), h->point().point()) == CGAL::EQUAL) continue;  // --raw duplicate
      if (power4((*(it - 1))->point(), (*it)->point(), h->point()) == CGAL::ON_ORIENTED_BOUNDARY)
        ++d.borderline_hidden;
    }
  }
  return d;
}

}  // namespace

int main(int argc, char** argv) {
  std::string in_path = "-", out_path = "-";
  bool want_time = false, want_degen = false, want_validate = false, raw = false;
  bool have_in = false;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "-o" || a == "--output") {
      if (i + 1 >= argc) die("-o needs a file name");
      out_path = argv[++i];
    } else if (a == "--time") {
      want_time = true;
    } else if (a == "--degeneracy") {
      want_degen = true;
    } else if (a == "--validate") {
      want_validate = true;
    } else if (a == "--raw") {
      raw = true;
    } else if (a == "-h" || a == "--help") {
      std::printf(
          "usage: rt2 [FILE|-] [-o OUT] [--time] [--degeneracy] [--validate] [--raw]\n");
      return 0;
    } else if (!a.empty() && a[0] == '-' && a != "-") {
      die("unknown option " + a);
    } else {
      if (have_in) die("more than one input file given");
      in_path = a;
      have_in = true;
    }
  }

  std::string text;
  {
    std::FILE* f = in_path == "-" ? stdin : std::fopen(in_path.c_str(), "rb");
    if (!f) die("cannot open " + in_path + ": " + std::strerror(errno));
    if (!read_all(f, text)) die("read error on " + in_path);
    if (f != stdin) std::fclose(f);
  }
  const std::string name = in_path == "-" ? "<stdin>" : in_path;
  Input in = parse_input(text, name);
  std::string().swap(text);
  const std::uint32_t n = static_cast<std::uint32_t>(in.x.size());

  // Deduplicate (see header): survivor of each equal-(x, y) group is the
  // heaviest point, ties broken by the smallest index.
  auto t0 = std::chrono::steady_clock::now();
  std::vector<std::pair<WPoint, std::uint32_t>> pts;
  pts.reserve(n);
  if (raw) {
    for (std::uint32_t i = 0; i < n; ++i)
      pts.emplace_back(WPoint(Point(in.x[i], in.y[i]), in.w[i]), i);
  } else {
    std::vector<std::uint32_t> ord(n);
    for (std::uint32_t i = 0; i < n; ++i) ord[i] = i;
    std::sort(ord.begin(), ord.end(), [&](std::uint32_t a, std::uint32_t b) {
      if (in.x[a] != in.x[b]) return in.x[a] < in.x[b];
      if (in.y[a] != in.y[b]) return in.y[a] < in.y[b];
      if (in.w[a] != in.w[b]) return in.w[a] > in.w[b];
      return a < b;
    });
    std::vector<std::uint32_t> keep;
    keep.reserve(n);
    for (std::uint32_t k = 0; k < n; ++k) {
      std::uint32_t i = ord[k];
      if (k > 0 && in.x[ord[k - 1]] == in.x[i] && in.y[ord[k - 1]] == in.y[i]) continue;
      keep.push_back(i);
    }
    std::sort(keep.begin(), keep.end());  // insert in input order (CGAL re-sorts anyway)
    for (std::uint32_t i : keep) pts.emplace_back(WPoint(Point(in.x[i], in.y[i]), in.w[i]), i);
  }
  const size_t n_inserted = pts.size();
  auto t1 = std::chrono::steady_clock::now();

  RT rt;
  rt.insert(pts.begin(), pts.end());
  auto t2 = std::chrono::steady_clock::now();
  std::vector<std::pair<WPoint, std::uint32_t>>().swap(pts);

  // Collect results.
  std::vector<char> is_vertex(n, 0);
  std::vector<std::uint32_t> vertices;
  vertices.reserve(rt.number_of_vertices());
  for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v) {
    std::uint32_t i = v->info();
    if (i >= n || is_vertex[i]) {
      std::fprintf(stderr, "rt2: internal error: vertex info %u repeated or out of range\n", i);
      return 2;
    }
    is_vertex[i] = 1;
    vertices.push_back(i);
  }
  std::sort(vertices.begin(), vertices.end());

  std::vector<std::array<std::uint32_t, 3>> faces;
  if (rt.dimension() == 2) {
    faces.reserve(rt.number_of_faces());
    for (auto f = rt.finite_faces_begin(); f != rt.finite_faces_end(); ++f) {
      std::array<std::uint32_t, 3> t = {f->vertex(0)->info(), f->vertex(1)->info(),
                                        f->vertex(2)->info()};
      int m = 0;
      if (t[1] < t[m]) m = 1;
      if (t[2] < t[m]) m = 2;
      faces.push_back({t[m], t[(m + 1) % 3], t[(m + 2) % 3]});
    }
    std::sort(faces.begin(), faces.end());
  }

  bool ok = true;
  if (want_validate) {
    if (!rt.is_valid()) {
      std::fprintf(stderr, "rt2: validation: CGAL is_valid() failed\n");
      ok = false;
    }
    size_t hidden_cgal = rt.number_of_hidden_vertices();
    if (!raw && vertices.size() + hidden_cgal != n_inserted) {
      std::fprintf(stderr, "rt2: validation: %zu vertices + %zu hidden != %zu inserted\n",
                   vertices.size(), hidden_cgal, n_inserted);
      ok = false;
    }
    // Every hidden vertex must carry a distinct, non-vertex index.
    std::vector<char> seen(n, 0);
    for (auto h = rt.hidden_vertices_begin(); h != rt.hidden_vertices_end(); ++h) {
      std::uint32_t i = h->info();
      if (i >= n || is_vertex[i] || seen[i]) {
        std::fprintf(stderr, "rt2: validation: bad hidden vertex info %u\n", i);
        ok = false;
        break;
      }
      seen[i] = 1;
    }
  }

  // Write output.
  std::string out;
  out.reserve(64 + 11 * size_t(n) + 24 * faces.size());
  out += "n_input ";
  append_uint(out, n);
  out += "\ndimension ";
  out += std::to_string(rt.dimension());
  out += "\nvertices ";
  append_uint(out, vertices.size());
  out += '\n';
  for (std::uint32_t i : vertices) {
    append_uint(out, i);
    out += '\n';
  }
  out += "hidden ";
  append_uint(out, n - vertices.size());
  out += '\n';
  for (std::uint32_t i = 0; i < n; ++i)
    if (!is_vertex[i]) {
      append_uint(out, i);
      out += '\n';
    }
  out += "faces ";
  append_uint(out, faces.size());
  out += '\n';
  for (const auto& t : faces) {
    append_uint(out, t[0]);
    out += ' ';
    append_uint(out, t[1]);
    out += ' ';
    append_uint(out, t[2]);
    out += '\n';
  }
  {
    std::FILE* f = out_path == "-" ? stdout : std::fopen(out_path.c_str(), "wb");
    if (!f) die("cannot open " + out_path + " for writing: " + std::strerror(errno));
    if (std::fwrite(out.data(), 1, out.size(), f) != out.size() || std::fflush(f) != 0)
      die("write error on " + out_path);
    if (f != stdout) std::fclose(f);
  }

  if (want_time) {
    std::fprintf(stderr, "cgal_build_seconds %.6f\n",
                 std::chrono::duration<double>(t2 - t1).count());
    std::fprintf(stderr, "dedupe_seconds %.6f\n", std::chrono::duration<double>(t1 - t0).count());
    std::fprintf(stderr, "peak_rss_kb %ld\n", peak_rss_kb());
  }
  if (want_degen) {
    Degeneracy d = report_degeneracy(rt);
    std::fprintf(stderr, "flat_edges %ld\nborderline_vertices %ld\nborderline_hidden %ld\n",
                 d.flat_edges, d.borderline_vertices, d.borderline_hidden);
    std::fprintf(stderr, "general_position %d\n",
                 (d.flat_edges == 0 && d.borderline_vertices == 0 && d.borderline_hidden == 0)
                     ? 1
                     : 0);
  }
  return ok ? 0 : 2;
}
