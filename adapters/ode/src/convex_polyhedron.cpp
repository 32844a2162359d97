#include "convex_polyhedron.hpp"

#include <fracture/world/adapter_kit/check_hull.hpp>
#include <fracture/world/adapter_kit/point_hull.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace fracture::ode::detail {
namespace {

// A face whose Newell vector (twice its area) is below this times the hull's extent squared has
// no usable normal.
constexpr double kSliverArea = 1e-12;

// Fills edges from polygons: every directed face edge, sorted by its undirected key; each key
// must appear exactly twice (else false).
bool fill_edges(ConvexPolyhedron& p) {
  std::vector<std::array<unsigned, 3>> half;  // min vertex, max vertex, face
  half.reserve(p.polygons.size());
  for (unsigned f = 0, faces = p.face_count(); f < faces; ++f)
    for (unsigned k = 0, n = p.face_size(f); k < n; ++k) {
      const unsigned a = p.face_vertex(f, k), b = p.face_vertex(f, (k + 1) % n);
      half.push_back({std::min(a, b), std::max(a, b), f});
    }
  std::sort(half.begin(), half.end());
  p.edges.clear();
  p.edges.reserve(half.size() / 2);
  for (std::size_t i = 0; i < half.size(); i += 2) {
    if (i + 1 >= half.size() || half[i][0] != half[i + 1][0] || half[i][1] != half[i + 1][1]) return false;
    if (i + 2 < half.size() && half[i + 2][0] == half[i][0] && half[i + 2][1] == half[i][1]) return false;
    p.edges.push_back({half[i][0], half[i][1], half[i][2], half[i + 1][2]});
  }
  return true;
}

// Fills planes (Newell normals, outward; d = the furthest vertex so every vertex is inside
// every plane) and edges from points and polygons. False when a face is degenerate, the origin is
// not strictly inside, or an edge is not shared by exactly two faces.
bool finish(ConvexPolyhedron& p, double extent) {
  p.face_start.clear();
  for (std::size_t s = 0; s < p.polygons.size(); s += p.polygons[s] + 1) p.face_start.push_back(unsigned(s));
  const unsigned faces = p.face_count(), vertices = p.vertex_count();
  p.planes.assign(4 * std::size_t(faces), 0);
  for (unsigned f = 0; f < faces; ++f) {
    const unsigned n = p.face_size(f);
    unsigned* idx = &p.polygons[p.face_start[f] + 1];
    Eigen::Vector3d normal = Eigen::Vector3d::Zero(), centroid = Eigen::Vector3d::Zero();
    for (unsigned k = 0; k < n; ++k) {
      normal += p.vertex(idx[k]).cross(p.vertex(idx[(k + 1) % n]));
      centroid += p.vertex(idx[k]);
    }
    if (!(normal.norm() > kSliverArea * extent * extent)) return false;
    normal.normalize();
    if (normal.dot(centroid) < 0) {  // seen from outside it ran clockwise
      std::reverse(idx, idx + n);
      normal = -normal;
    }
    double d = -INFINITY;
    for (unsigned v = 0; v < vertices; ++v) d = std::max(d, normal.dot(p.vertex(v)));
    if (!(d > 1e-9 * extent)) return false;  // flat: the centre lies on a face
    for (int c = 0; c < 3; ++c) p.planes[4 * f + c] = normal[c];
    p.planes[4 * f + 3] = d;
  }
  return fill_edges(p);
}

ConvexPolyhedron make_unit_box() {
  ConvexPolyhedron box;
  for (int i = 0; i < 8; ++i)
    for (int c = 0; c < 3; ++c) box.points.push_back((i >> c) & 1 ? 1.0 : -1.0);
  // Vertex i has coordinate c positive when bit c of i is set.
  box.polygons = {4, 1, 3, 7, 5, 4, 0, 4, 6, 2, 4, 2, 6, 7, 3, 4, 0, 1, 5, 4, 4, 4, 5, 7, 6, 4, 0, 2, 3, 1};
  finish(box, 1.0);
  return box;
}

}  // namespace

std::string make_convex_hull(const std::vector<Eigen::Vector3d>& cloud, unsigned max_vertices, ConvexPolyhedron& out, Eigen::Vector3d& centre) {
  const Result<ConvexHull> hull = adapter_kit::point_hull(cloud, int(max_vertices));
  if (!hull) return hull.error().message;
  const char* why = make_convex_polyhedron(hull.value(), out, centre);
  return why ? why : "";
}

const char* make_convex_polyhedron(const ConvexHull& hull, ConvexPolyhedron& p, Eigen::Vector3d& centre) {
  if (const char* why = adapter_kit::hull_error(hull)) return why;
  centre.setZero();
  for (const Eigen::Vector3d& v : hull.vertices) centre += v;
  centre /= double(hull.num_vertices());
  double extent = 0;
  p.points.resize(3 * hull.vertices.size());
  for (std::size_t i = 0; i < hull.vertices.size(); ++i) {
    const Eigen::Vector3d x = hull.vertices[i] - centre;
    extent = std::max(extent, x.norm());
    for (int c = 0; c < 3; ++c) p.points[3 * i + c] = x[c];
  }
  const unsigned faces = unsigned(hull.num_faces());
  p.planes.resize(4 * std::size_t(faces));
  p.face_start.resize(faces);
  p.polygons.resize(hull.face_vertices.size() + faces);
  for (unsigned f = 0, at = 0; f < faces; ++f) {
    const int begin = hull.face_offsets[f], end = hull.face_offsets[f + 1];
    const Eigen::Vector3d n = hull.planes[f].head<3>();
    const double d = hull.planes[f].w() - n.dot(centre);
    if (!(d > 1e-9 * extent)) return "a hull's vertex mean is not strictly inside every face plane";
    Eigen::Vector3d newell = Eigen::Vector3d::Zero();  // twice the face's area along its normal
    for (int k = begin; k < end; ++k) {
      const int next = k + 1 < end ? k + 1 : begin;
      newell +=
          hull.vertices[std::size_t(hull.face_vertices[std::size_t(k)])].cross(hull.vertices[std::size_t(hull.face_vertices[std::size_t(next)])]);
    }
    if (!(newell.dot(n) > kSliverArea * extent * extent)) return "a hull face is wound clockwise seen from outside its plane, or has no area";
    for (int c = 0; c < 3; ++c) p.planes[4 * f + c] = n[c];
    p.planes[4 * f + 3] = d;
    p.face_start[f] = at;
    p.polygons[at++] = unsigned(end - begin);
    for (int k = begin; k < end; ++k) p.polygons[at++] = unsigned(hull.face_vertices[std::size_t(k)]);
  }
  if (!fill_edges(p)) return "a hull edge is not shared by exactly two faces";
  return nullptr;
}

void make_box(const Eigen::Vector3d& half_extents, ConvexPolyhedron& box) {
  static const ConvexPolyhedron unit = make_unit_box();
  box.points = unit.points;
  box.planes = unit.planes;
  box.polygons = unit.polygons;
  box.face_start = unit.face_start;
  box.edges = unit.edges;
  for (std::size_t i = 0; i < box.points.size(); ++i) box.points[i] *= half_extents[int(i % 3)];
  for (unsigned f = 0; f < box.face_count(); ++f) {
    int axis = 0;
    while (box.planes[4 * f + axis] == 0) ++axis;
    box.planes[4 * f + 3] = half_extents[axis];
  }
}

}  // namespace fracture::ode::detail
