#include "convex_contact.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace fracture::ode::detail {
namespace {

using Vec3 = Eigen::Vector3d;

// An edge axis must beat the best face axis by this much to be used (face contacts give several
// points and are stable): Gregorius' relative tolerances plus an absolute one (m).
constexpr double kRelEdgeTolerance = 0.90, kRelFaceTolerance = 0.98, kAbsTolerance = 1e-4;

// Whether the arcs a-b and c-d of the Gauss map cross, i.e. edges with adjacent face normals
// (a, b) and (c, d) form a face of the Minkowski difference (c, d already negated).
bool is_minkowski_face(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3 bxa = b.cross(a), dxc = d.cross(c);
  const double cba = c.dot(bxa), dba = d.dot(bxa), adc = a.dot(dxc), bdc = b.dot(dxc);
  return cba * dba < 0 && adc * bdc < 0 && cba * bdc > 0;
}

// Closest points of segments p1-q1 and p2-q2 (Ericson, Real-Time Collision Detection 5.1.9).
std::pair<Vec3, Vec3> closest_points(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2) {
  const Vec3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r), c = d1.dot(r), b = d1.dot(d2);
  const double denom = a * e - b * b;
  double s = denom > 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
  double t = e > 0 ? (b * s + f) / e : 0.0;
  if (t < 0) {
    t = 0;
    s = a > 0 ? std::clamp(-c / a, 0.0, 1.0) : 0.0;
  } else if (t > 1) {
    t = 1;
    s = a > 0 ? std::clamp((b - c) / a, 0.0, 1.0) : 0.0;
  }
  return {p1 + s * d1, p2 + t * d2};
}

// Sutherland-Hodgman: keeps the part of polygon `in` with s·x <= offset.
void clip(const std::vector<Vec3>& in, const Vec3& s, double offset, std::vector<Vec3>& out) {
  out.clear();
  for (std::size_t i = 0; i < in.size(); ++i) {
    const Vec3& p = in[i];
    const Vec3& q = in[(i + 1) % in.size()];
    const double dp = s.dot(p) - offset, dq = s.dot(q) - offset;
    if (dp <= 0) out.push_back(p);
    if ((dp < 0 && dq > 0) || (dp > 0 && dq < 0)) out.push_back(p + (q - p) * (dp / (dp - dq)));
  }
}

}  // namespace

int ConvexContact::collide(const ConvexPolyhedron& a, const Placement& pa, dGeomID g1, const ConvexPolyhedron& b, const Placement& pb, dGeomID g2,
                           dContactGeom* out, int max_contacts) {
  if (max_contacts < 1) return 0;
  // Everything in a's frame.
  const Eigen::Matrix3d R = pa.rotation.transpose() * pb.rotation;
  const Vec3 t = pa.rotation.transpose() * (pb.position - pa.position);
  b_points_.resize(b.vertex_count());
  for (unsigned v = 0; v < b.vertex_count(); ++v) b_points_[v] = R * b.vertex(v) + t;
  b_normals_.resize(b.face_count());
  for (unsigned f = 0; f < b.face_count(); ++f) b_normals_[f] = R * b.normal(f);
  auto b_normal = [&](unsigned f) -> const Vec3& { return b_normals_[f]; };
  auto b_offset = [&](unsigned f) { return b.offset(f) + b_normal(f).dot(t); };

  // Face axes of a, then of b: separation = how far the other's deepest vertex is outside.
  double sep_a = -INFINITY, sep_b = -INFINITY;
  unsigned face_a = 0, face_b = 0;
  for (unsigned f = 0; f < a.face_count(); ++f) {
    double s = INFINITY;
    for (const Vec3& x : b_points_) s = std::min(s, a.normal(f).dot(x));
    s -= a.offset(f);
    if (s > 0) return 0;
    if (s > sep_a) sep_a = s, face_a = f;
  }
  for (unsigned f = 0; f < b.face_count(); ++f) {
    const Vec3 n = b_normal(f);
    double s = INFINITY;
    for (unsigned v = 0; v < a.vertex_count(); ++v) s = std::min(s, n.dot(a.vertex(v)));
    s -= b_offset(f);
    if (s > 0) return 0;
    if (s > sep_b) sep_b = s, face_b = f;
  }
  // Edge pairs that build a face of the Minkowski difference; the axis points from a to b.
  double sep_e = -INFINITY;
  Vec3 axis_e = Vec3::Zero();
  const ConvexPolyhedron::Edge* best_ea = nullptr;
  const ConvexPolyhedron::Edge* best_eb = nullptr;
  for (const auto& ea : a.edges) {
    const Vec3 pa0 = a.vertex(ea.v0), da = a.vertex(ea.v1) - pa0;
    const Vec3 na0 = a.normal(ea.f0), na1 = a.normal(ea.f1);
    for (const auto& eb : b.edges) {
      if (!is_minkowski_face(na0, na1, -b_normal(eb.f0), -b_normal(eb.f1))) continue;
      const Vec3 db = b_points_[eb.v1] - b_points_[eb.v0];
      Vec3 n = da.cross(db);
      const double len = n.norm();
      if (!(len > 1e-6 * std::sqrt(da.squaredNorm() * db.squaredNorm()))) continue;  // parallel
      n /= len;
      if (n.dot(pa0) < 0) n = -n;  // a's origin is inside a
      const double s = n.dot(b_points_[eb.v0] - pa0);
      if (s > 0) return 0;
      if (s > sep_e) sep_e = s, axis_e = n, best_ea = &ea, best_eb = &eb;
    }
  }

  auto emit = [&](int k, const Vec3& pos, const Vec3& normal_b_to_a, double depth) {
    dContactGeom& c = out[k];
    const Vec3 p = pa.rotation * pos + pa.position, n = pa.rotation * normal_b_to_a;
    for (int i = 0; i < 3; ++i) c.pos[i] = p[i], c.normal[i] = n[i];
    c.pos[3] = c.normal[3] = 0;
    c.depth = depth;
    c.g1 = g1;
    c.g2 = g2;
    c.side1 = c.side2 = -1;
  };

  if (best_ea && sep_e > kRelEdgeTolerance * std::max(sep_a, sep_b) + kAbsTolerance) {
    const Vec3 on_a = closest_points(a.vertex(best_ea->v0), a.vertex(best_ea->v1), b_points_[best_eb->v0], b_points_[best_eb->v1]).first;
    emit(0, on_a, -axis_e, -sep_e);
    return 1;
  }

  // Face contact: the reference face is a's unless b's is clearly better.
  const bool ref_is_a = !(sep_b > kRelFaceTolerance * sep_a + kAbsTolerance);
  const Vec3 ref_n = ref_is_a ? Vec3(a.normal(face_a)) : b_normal(face_b);
  const double ref_d = ref_is_a ? a.offset(face_a) : b_offset(face_b);
  auto ref_vertex = [&](unsigned k) -> Vec3 { return ref_is_a ? Vec3(a.vertex(a.face_vertex(face_a, k))) : b_points_[b.face_vertex(face_b, k)]; };
  const unsigned ref_size = ref_is_a ? a.face_size(face_a) : b.face_size(face_b);
  // The incident face: the other's face most anti-parallel to the reference normal.
  const ConvexPolyhedron& inc = ref_is_a ? b : a;
  unsigned inc_face = 0;
  double most = INFINITY;
  for (unsigned f = 0; f < inc.face_count(); ++f) {
    const double c = (ref_is_a ? b_normal(f) : Vec3(a.normal(f))).dot(ref_n);
    if (c < most) most = c, inc_face = f;
  }
  clip_in_.clear();
  for (unsigned k = 0; k < inc.face_size(inc_face); ++k) {
    const unsigned v = inc.face_vertex(inc_face, k);
    clip_in_.push_back(ref_is_a ? b_points_[v] : Vec3(a.vertex(v)));
  }
  for (unsigned k = 0; k < ref_size && !clip_in_.empty(); ++k) {
    const Vec3 v0 = ref_vertex(k), v1 = ref_vertex((k + 1) % ref_size);
    const Vec3 side = (v1 - v0).cross(ref_n);  // outward for a CCW face
    clip(clip_in_, side, side.dot(v0), clip_out_);
    std::swap(clip_in_, clip_out_);
  }
  // ODE's normal points from b towards a: -n for a's face, n for b's.
  const Vec3 normal = ref_is_a ? Vec3(-ref_n) : ref_n;
  int count = 0;
  // Points on a's surface: b's incident points move onto a's reference face.
  for (const Vec3& x : clip_in_) {
    const double dist = ref_n.dot(x) - ref_d;
    if (dist <= 0 && count < max_contacts) emit(count++, ref_is_a ? Vec3(x - dist * ref_n) : x, normal, -dist);
  }
  if (count == 0) {  // clipping missed the overlap (near an edge): the other's deepest vertex
    const double sep = ref_is_a ? sep_a : sep_b;
    Vec3 deepest = Vec3::Zero();
    double lowest = INFINITY;
    for (unsigned v = 0; v < inc.vertex_count(); ++v) {
      const Vec3 x = ref_is_a ? b_points_[v] : Vec3(a.vertex(v));
      if (ref_n.dot(x) < lowest) lowest = ref_n.dot(x), deepest = x;
    }
    if (ref_is_a) deepest -= (ref_n.dot(deepest) - ref_d) * ref_n;
    emit(count++, deepest, normal, -sep);
  }
  return count;
}

int reduce_contacts(dContactGeom* c, int n, int keep) {
  if (n <= keep) return n;
  auto pos = [&](int i) { return Vec3(c[i].pos[0], c[i].pos[1], c[i].pos[2]); };
  auto take = [&](int chosen, int best) { std::swap(c[chosen], c[best]); };
  int best = 0;
  for (int i = 1; i < n; ++i)
    if (c[i].depth > c[best].depth) best = i;
  take(0, best);
  for (int k = 1; k < keep; ++k) {
    // The second point is the furthest from the first, the third spans the largest triangle,
    // the rest are furthest from all chosen (farthest-point sampling).
    double best_score = -1;
    best = k;
    for (int i = k; i < n; ++i) {
      double score;
      if (k == 2) {
        score = (pos(i) - pos(0)).cross(pos(1) - pos(0)).squaredNorm();
      } else {
        score = INFINITY;
        for (int j = 0; j < k; ++j) score = std::min(score, (pos(i) - pos(j)).squaredNorm());
      }
      if (score > best_score) best_score = score, best = i;
    }
    take(k, best);
  }
  return keep;
}

}  // namespace fracture::ode::detail
