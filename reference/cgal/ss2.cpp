// ss2 -- CGAL reference harness for powerpack's straight skeleton.
//
// Reads a polygon: one "x y" vertex per line for the outer ring, then for each
// hole a line "hole" followed by its vertices. '#' starts a comment to the end of
// the line; blank lines are ignored. Orientation is normalised here (outer CCW,
// holes CW), as CGAL requires. Builds CGAL::create_interior_straight_skeleton_2
// over Exact_predicates_inexact_constructions_kernel and prints every skeleton
// (non-contour) vertex as "x y time" (%.17g), sorted, preceded by "nodes N".
//
// Usage: ss2 FILE [--time REPS]
//   --time REPS  also build the skeleton REPS times and print to stderr
//                "cgal_seconds_per_skeleton S" (construction only, no parsing).
// Exit status: 0 ok, 1 bad input or usage, 2 CGAL returned no skeleton.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_with_holes_2.h>
#include <CGAL/create_straight_skeleton_from_polygon_with_holes_2.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef K::Point_2 Point;
typedef CGAL::Polygon_2<K> Polygon;
typedef CGAL::Polygon_with_holes_2<K> PolygonWithHoles;

static bool read_polygon(std::istream& in, PolygonWithHoles& out) {
  std::vector<Polygon> rings(1);
  std::string line;
  while (std::getline(in, line)) {
    auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream ls(line);
    std::string first;
    if (!(ls >> first)) continue;
    if (first == "hole") {
      rings.emplace_back();
      continue;
    }
    double x = 0, y = 0;
    try {
      x = std::stod(first);
    } catch (...) {
      return false;
    }
    if (!(ls >> y)) return false;
    rings.back().push_back(Point(x, y));
  }
  if (rings[0].size() < 3) return false;
  if (rings[0].is_clockwise_oriented()) rings[0].reverse_orientation();
  out = PolygonWithHoles(rings[0]);
  for (size_t i = 1; i < rings.size(); ++i) {
    if (rings[i].size() < 3) return false;
    if (rings[i].is_counterclockwise_oriented()) rings[i].reverse_orientation();
    out.add_hole(rings[i]);
  }
  return true;
}

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: ss2 FILE [--time REPS]\n";
    return 1;
  }
  long reps = 0;
  for (int i = 2; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--time" && i + 1 < argc) {
      reps = std::atol(argv[++i]);
    } else {
      std::cerr << "ss2: unknown argument " << a << "\n";
      return 1;
    }
  }
  std::ifstream f(argv[1]);
  PolygonWithHoles poly;
  if (!f || !read_polygon(f, poly)) {
    std::cerr << "ss2: cannot read polygon " << argv[1] << "\n";
    return 1;
  }
  auto ss = CGAL::create_interior_straight_skeleton_2(poly, K());
  if (!ss) {
    std::cerr << "ss2: CGAL built no skeleton\n";
    return 2;
  }
  std::vector<std::array<double, 3>> nodes;
  for (auto v = ss->vertices_begin(); v != ss->vertices_end(); ++v) {
    if (v->is_skeleton()) nodes.push_back({v->point().x(), v->point().y(), v->time()});
  }
  std::sort(nodes.begin(), nodes.end());
  std::printf("nodes %zu\n", nodes.size());
  for (auto& n : nodes) std::printf("%.17g %.17g %.17g\n", n[0], n[1], n[2]);
  if (reps > 0) {
    size_t sink = 0;
    auto t0 = std::chrono::steady_clock::now();
    for (long r = 0; r < reps; ++r) {
      auto s = CGAL::create_interior_straight_skeleton_2(poly, K());
      sink += s->size_of_vertices();
    }
    auto t1 = std::chrono::steady_clock::now();
    double secs = std::chrono::duration<double>(t1 - t0).count() / double(reps);
    std::fprintf(stderr, "cgal_seconds_per_skeleton %.9g\nsink %zu\n", secs, sink);
  }
  return 0;
}
