#include "convex_polyhedron.hpp"

#include <LinearMath/btConvexHullComputer.h>

#include "check_hull.hpp"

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
  box.polygons = {4, 1, 3, 7, 5,  4, 0, 4, 6, 2,  4, 2, 6, 7, 3,
                  4, 0, 1, 5, 4,  4, 4, 5, 7, 6,  4, 0, 2, 3, 1};
  finish(box, 1.0);
  return box;
}

}  // namespace

namespace {

// The hull vertex furthest along each of `count` directions spread over the sphere (golden-angle
// spiral): the hull of these keeps the extremes in every direction.
std::vector<Eigen::Vector3d> extremes(const btConvexHullComputer& hull, const std::vector<Eigen::Vector3d>& cloud,
                                      unsigned count) {
  const double golden = M_PI * (3 - std::sqrt(5.0));
  std::vector<int> chosen;
  for (unsigned k = 0; k < count; ++k) {
    const double z = 1 - (2 * k + 1.0) / count, r = std::sqrt(1 - z * z);
    const Eigen::Vector3d dir(r * std::cos(golden * k), r * std::sin(golden * k), z);
    int best = hull.original_vertex_index[0];
    for (int v = 1; v < hull.vertices.size(); ++v)
      if (cloud[std::size_t(hull.original_vertex_index[v])].dot(dir) > cloud[std::size_t(best)].dot(dir))
        best = hull.original_vertex_index[v];
    chosen.push_back(best);
  }
  std::sort(chosen.begin(), chosen.end());
  chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());
  std::vector<Eigen::Vector3d> kept;
  for (int i : chosen) kept.push_back(cloud[std::size_t(i)]);
  return kept;
}

// Faces with no area in the exact coordinates: the hull computer works on a rounded integer grid,
// so points of `source` that are collinear (a straight crack edge) or coincident can come out as a
// sliver face. Marks every vertex of such a face but the two furthest apart (the others lie on
// the segment between them, so dropping them leaves the hull unchanged); false when a sliver is
// not that thin.
bool mark_slivers(const ConvexPolyhedron& p, double extent, std::vector<char>& drop) {
  for (unsigned f = 0; f < p.face_count(); ++f) {
    const unsigned n = p.face_size(f);
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    for (unsigned k = 0; k < n; ++k) normal += p.vertex(p.face_vertex(f, k)).cross(p.vertex(p.face_vertex(f, (k + 1) % n)));
    if (normal.norm() > kSliverArea * extent * extent) continue;
    unsigned a = 0, b = 0;
    double far = -1;
    for (unsigned i = 0; i < n; ++i)
      for (unsigned j = i + 1; j < n; ++j) {
        const double d = (p.vertex(p.face_vertex(f, i)) - p.vertex(p.face_vertex(f, j))).norm();
        if (d > far) far = d, a = i, b = j;
      }
    const Eigen::Vector3d pa = p.vertex(p.face_vertex(f, a)), ab = p.vertex(p.face_vertex(f, b)) - pa;
    for (unsigned k = 0; k < n; ++k) {
      if (k == a || k == b) continue;
      const Eigen::Vector3d x = p.vertex(p.face_vertex(f, k)) - pa;
      const double t = ab.squaredNorm() > 0 ? std::clamp(x.dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
      if ((x - t * ab).norm() > 1e-6 * extent) return false;
      drop[p.face_vertex(f, k)] = 1;
    }
  }
  return true;
}

}  // namespace

std::optional<ConvexPolyhedron> make_convex_hull(const std::vector<Eigen::Vector3d>& cloud, Eigen::Vector3d& centre,
                                                 unsigned max_vertices) {
  if (cloud.size() < 4) return std::nullopt;
  for (const auto& x : cloud)
    if (!x.allFinite()) return std::nullopt;
  std::vector<Eigen::Vector3d> source = cloud;
  btConvexHullComputer hull;
  for (int attempt = 0; attempt < 8; ++attempt) {
    hull.compute(source[0].data(), int(sizeof(Eigen::Vector3d)), int(source.size()), 0, 0);
    if (hull.original_vertex_index.size() != hull.vertices.size()) return std::nullopt;
    if (unsigned(hull.vertices.size()) > max_vertices) {
      source = extremes(hull, source, max_vertices);
      if (source.size() < 4) return std::nullopt;
      continue;
    }
    const int vertices = hull.vertices.size(), faces = hull.faces.size();
    if (vertices < 4 || faces < 4) return std::nullopt;

    // The caller's exact points, re-centred on their mean.
    auto point = [&](int v) -> const Eigen::Vector3d& { return source[std::size_t(hull.original_vertex_index[v])]; };
    centre.setZero();
    for (int v = 0; v < vertices; ++v) centre += point(v);
    centre /= vertices;
    ConvexPolyhedron p;
    double extent = 0;
    for (int v = 0; v < vertices; ++v) {
      const Eigen::Vector3d x = point(v) - centre;
      extent = std::max(extent, x.norm());
      p.points.insert(p.points.end(), {x.x(), x.y(), x.z()});
    }
    for (int f = 0; f < faces; ++f) {
      const std::size_t count_at = p.polygons.size();
      p.polygons.push_back(0);
      const btConvexHullComputer::Edge* first = &hull.edges[hull.faces[f]];
      const btConvexHullComputer::Edge* e = first;
      do {
        p.polygons.push_back(unsigned(e->getTargetVertex()));
        e = e->getNextEdgeOfFace();
      } while (e != first && p.polygons.size() - count_at <= std::size_t(vertices));
      p.polygons[count_at] = unsigned(p.polygons.size() - count_at - 1);
      if (p.polygons[count_at] < 3) return std::nullopt;
      p.face_start.push_back(unsigned(count_at));
    }
    std::vector<char> drop(std::size_t(vertices), 0);
    if (!mark_slivers(p, extent, drop)) return std::nullopt;
    if (std::find(drop.begin(), drop.end(), 1) == drop.end()) {
      if (!finish(p, extent)) return std::nullopt;
      return p;
    }
    std::vector<Eigen::Vector3d> kept;  // the hull's vertices without the slivers' extra points
    for (int v = 0; v < vertices; ++v)
      if (!drop[std::size_t(v)]) kept.push_back(point(v));
    if (kept.size() < 4) return std::nullopt;
    source = std::move(kept);
  }
  return std::nullopt;
}

const char* make_convex_polyhedron(const ConvexHull& hull, ConvexPolyhedron& p, Eigen::Vector3d& centre) {
  if (const char* why = adapter_detail::hull_error(hull)) return why;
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
      newell += hull.vertices[std::size_t(hull.face_vertices[std::size_t(k)])].cross(
          hull.vertices[std::size_t(hull.face_vertices[std::size_t(next)])]);
    }
    if (!(newell.dot(n) > kSliverArea * extent * extent))
      return "a hull face is wound clockwise seen from outside its plane, or has no area";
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
