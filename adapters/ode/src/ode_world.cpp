#include "fracture/ode/ode_world.hpp"

#include <ode/ode.h>

#include <fracture/world/adapter_kit/check_body_desc.hpp>
#include <fracture/world/adapter_kit/slot_table.hpp>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <deque>
#include <mutex>
#include <unordered_map>
#include <utility>
#include <vector>

#include "convex_contact.hpp"
#include "convex_polyhedron.hpp"

namespace fracture::ode {
namespace {

// The adapter's share of ODE's initialisation: dInitODE2 when the first OdeWorld appears,
// dCloseODE when the last one goes (ODE's own counter is not thread-safe, hence the mutex).
std::mutex g_ode_mutex;
int g_ode_users = 0;

void acquire_ode() {
  std::lock_guard<std::mutex> lock(g_ode_mutex);
  if (g_ode_users++ == 0) dInitODE2(0);
  dAllocateODEDataForThread(dAllocateMaskAll);  // collision data for this thread; idempotent
}

// ODE's solvers use process-wide state: dWorldQuickStep reorders its constraints with one random
// generator (dRandInt), and the LCP failure of dWorldStep is only seen through the one message
// handler. Adapter steps therefore run under one lock (worlds in different threads step one at a
// time; collision still runs in parallel), and each QuickStep starts from the same seed, so the
// same world state gives the same step whatever ran before it.
std::mutex g_solver_mutex;

void quick_step(dWorldID world, double dt, int iterations) {
  dRandSetSeed(0);
  dWorldSetQuickStepNumIterations(world, std::max(1, iterations));
  dWorldQuickStep(world, dt);
}

void release_ode() {
  std::lock_guard<std::mutex> lock(g_ode_mutex);
  if (--g_ode_users == 0) dCloseODE();
}

bool finite_at_least(double x, double lo) { return std::isfinite(x) && x >= lo; }

bool valid_material(double friction, double restitution) {
  return finite_at_least(friction, 0) && finite_at_least(restitution, 0) && restitution <= 1;
}

double inverse_mass(dBodyID body) {
  if (!body || dBodyIsKinematic(body)) return 0;
  dMass m;
  dBodyGetMass(body, &m);
  return m.mass > 0 ? 1 / m.mass : 0;
}

Eigen::Vector3d point_velocity(dBodyID body, const dReal* point) {
  if (!body) return Eigen::Vector3d::Zero();
  dVector3 v;
  dBodyGetPointVel(body, point[0], point[1], point[2], v);
  return {v[0], v[1], v[2]};
}

detail::Placement placement_of(dGeomID g) {
  detail::Placement p;
  const dReal* x = dGeomGetPosition(g);
  const dReal* R = dGeomGetRotation(g);  // 3x4, row-major
  for (int i = 0; i < 3; ++i) {
    p.position[i] = x[i];
    for (int j = 0; j < 3; ++j) p.rotation(i, j) = R[4 * i + j];
  }
  return p;
}

// ODE's auto-disable with the settings' thresholds (the angular one raised to the linear one at
// the rim of a body of radius r, see BodySettings), instantaneous (one sample), time alone.
void set_sleeping(dBodyID body, const OdeWorld::BodySettings& s, double r) {
  const bool sleeps = s.sleeping_time >= 0 && std::isfinite(s.sleeping_time);
  dBodySetAutoDisableFlag(body, sleeps);
  if (!sleeps) return;
  dBodySetAutoDisableLinearThreshold(body, s.linear_sleeping_threshold);
  const double rim = r > 0 ? s.linear_sleeping_threshold / r : 0;
  dBodySetAutoDisableAngularThreshold(body, std::max(s.angular_sleeping_threshold, rim));
  dBodySetAutoDisableTime(body, s.sleeping_time);
  dBodySetAutoDisableSteps(body, 1);
  if (dBodyGetAutoDisableAverageSamplesCount(body) != 1) dBodySetAutoDisableAverageSamplesCount(body, 1);
  dBodyEnable(body);  // starts the countdowns from these settings (dBodyCreate started them from the world's)
}

std::uint64_t pair_key(std::uint32_t i, std::uint32_t j) { return (std::uint64_t(std::min(i, j)) << 32) | std::max(i, j); }

// Set by the message handler when dWorldStep's LCP reports a failure (under g_solver_mutex).
bool g_lcp_failed = false;
dMessageFunction* g_previous_handler = nullptr;

void lcp_message_handler(int errnum, const char* msg, va_list ap) {
  if (errnum == d_ERR_LCP)
    g_lcp_failed = true;  // handled by the fallback: no need to print it
  else if (g_previous_handler)
    g_previous_handler(errnum, msg, ap);
  else {  // ODE's own format
    std::fprintf(stderr, "\nODE Message %d: ", errnum);
    std::vfprintf(stderr, msg, ap);
    std::fprintf(stderr, "\n");
  }
}

struct Material {
  double friction = OdeWorld::kDefaultFriction;
  double restitution = 0;
};

struct Part {
  dGeomID geom = nullptr;
  std::unique_ptr<detail::ConvexPolyhedron> shape;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // of the geom in the body frame (m)
};

// What a BodyId stands for: a body (created or adopted) or a static helper (a geom alone).
struct Slot {
  dBodyID body = nullptr;         // nullptr: a static helper
  dGeomID static_geom = nullptr;  // add_ground_plane / add_static_box
  bool owned = false;             // made by create_body or a static helper (else adopted)
  std::vector<Part> parts;
  Material material;
  std::uint64_t sibling_group = 0;
  std::uint64_t created_step = 0;  // step_count when it was made
  bool small_debris = false;
};

struct PendingContact {  // a contact joint of the current step
  dJointFeedback* feedback;
  BodyId a, b;
  double inverse_mass_a, inverse_mass_b;
  Eigen::Vector3d point, normal;  // normal from b towards a
};

struct Snapshot {  // a body's state before a dWorldStep, for the fallback
  dBodyID body;
  dReal position[3], quaternion[4], linear[3], angular[3], force[3], torque[3];
};

}  // namespace

struct OdeWorld::Impl {
  dWorldID world = nullptr;
  dSpaceID space = nullptr;
  dJointGroupID group = nullptr;
  bool owns_world = false;                         // world and space
  dThreadingImplementationID threading = nullptr;  // make_default's world steps with its own
  bool owns_group = false;
  double step_size = kDefaultStepSize;
  StepSolver solver;
  BodySettings settings;
  std::string error;
  int joints_this_step = 0;  // contact joints collide() made since the last after_step
  int lcp_fallbacks = 0;
  std::vector<Snapshot> snapshots;
  std::uint64_t step_count = 0;  // after_step calls so far
  int steps_since_clear = 0;

  adapter_kit::SlotTable<Slot> slots;
  std::unordered_map<dBodyID, std::uint32_t> slot_by_body;
  std::unordered_map<dGeomID, std::uint32_t> slot_by_static_geom;
  std::unordered_map<dGeomID, const detail::ConvexPolyhedron*> shape_by_geom;
  std::unordered_map<dGeomID, Material> material_by_geom;
  std::unordered_map<std::uint64_t, std::uint64_t> blocked_pairs;  // slot pair -> last step seen

  detail::ConvexContact convex_contact;
  detail::ConvexPolyhedron box_a, box_b;  // scratch for ODE boxes
  dContactGeom raw[kMaxRawContacts];
  std::deque<dJointFeedback> feedback_pool;  // stable addresses; reused every step
  std::size_t feedback_used = 0;
  std::vector<PendingContact> pending;
  std::vector<ContactEvent> events;

  Impl(dWorldID w, dSpaceID s, dJointGroupID g, bool owns) : world(w), space(s), group(g), owns_world(owns) {
    acquire_ode();
    if (!group) {
      group = dJointGroupCreate(0);
      owns_group = true;
    }
  }

  ~Impl() {
    for (std::uint32_t i = 0; i < slots.slot_count(); ++i)
      if (slots.live(i)) destroy_slot(slots.id_of(i));
    if (owns_group) dJointGroupDestroy(group);
    if (owns_world) {
      dSpaceDestroy(space);
      dWorldDestroy(world);
      if (threading) dThreadingFreeImplementation(threading);
    }
    release_ode();
  }

  BodyId fail(std::string message) {
    error = std::move(message);
    return {};
  }

  // --- bodies ----------------------------------------------------------------------------------

  // The polyhedra of a description's parts and ready hulls, with their offsets; "" or the problem.
  static std::string make_parts(const RigidBodyDesc& desc, std::vector<Part>& parts) {
    parts.reserve(desc.parts.size() + desc.hulls.size());
    auto add_cloud = [&](const std::vector<Eigen::Vector3d>& cloud) -> std::string {
      Part part;
      part.shape = std::make_unique<detail::ConvexPolyhedron>();
      std::string why = detail::make_convex_hull(cloud, kMaxHullVertices, *part.shape, part.offset);
      if (why.empty()) parts.push_back(std::move(part));
      return why;
    };
    for (std::size_t k = 0; k < desc.parts.size(); ++k)
      if (std::string why = add_cloud(desc.parts[k]); !why.empty()) return "part " + std::to_string(k) + ": " + why;
    for (std::size_t k = 0; k < desc.hulls.size(); ++k) {
      const ConvexHull& hull = desc.hulls[k];
      if (hull.margin != 0) {  // shrunk for an engine with margins: its polytope's vertices as a part
        if (std::string why = add_cloud(hull.vertices); !why.empty()) return "hull " + std::to_string(k) + " (margin != 0, used as a part): " + why;
        continue;
      }
      Part part;
      part.shape = std::make_unique<detail::ConvexPolyhedron>();
      if (const char* why = detail::make_convex_polyhedron(hull, *part.shape, part.offset)) return "hull " + std::to_string(k) + ": " + why;
      parts.push_back(std::move(part));
    }
    return "";
  }

  // A checked description's body: its geoms, mass properties, pose, velocities, sleeping.
  BodyId create(const RigidBodyDesc& desc, std::vector<Part> parts) {
    const auto& I = desc.principal_inertia;
    dBodyID body = dBodyCreate(world);
    dMass m;
    dMassSetParameters(&m, desc.mass, 0, 0, 0, I.x(), I.y(), I.z(), 0, 0, 0);
    dBodySetMass(body, &m);
    dBodySetPosition(body, desc.position.x(), desc.position.y(), desc.position.z());
    const Eigen::Quaterniond q = desc.orientation.normalized();
    const dQuaternion dq = {q.w(), q.x(), q.y(), q.z()};
    dBodySetQuaternion(body, dq);
    dBodySetLinearVel(body, desc.linear_velocity.x(), desc.linear_velocity.y(), desc.linear_velocity.z());
    dBodySetAngularVel(body, desc.angular_velocity.x(), desc.angular_velocity.y(), desc.angular_velocity.z());
    double radius = 0;  // of the body's geometry about its centre of mass (m)
    for (const Part& part : parts)
      for (unsigned v = 0; v < part.shape->vertex_count(); ++v) radius = std::max(radius, (part.offset + part.shape->vertex(v)).norm());
    set_sleeping(body, settings, radius);
    for (Part& part : parts) {
      const detail::ConvexPolyhedron& s = *part.shape;
      part.geom = dCreateConvex(space, s.planes.data(), s.face_count(), s.points.data(), s.vertex_count(), s.polygons.data());
      dGeomSetBody(part.geom, body);
      dGeomSetOffsetPosition(part.geom, part.offset.x(), part.offset.y(), part.offset.z());
      shape_by_geom[part.geom] = &s;
    }
    Slot slot;
    slot.body = body;
    slot.owned = true;
    slot.parts = std::move(parts);
    slot.material = {desc.friction, desc.restitution};
    slot.sibling_group = desc.sibling_group;
    slot.created_step = step_count;
    slot.small_debris = desc.small_debris;
    const BodyId id = slots.insert(std::move(slot));
    slot_by_body[body] = id.index;
    return id;
  }

  // Checks a description (the kit's rules, then the hulls ODE needs) and makes its body.
  BodyId create_checked(const RigidBodyDesc& desc, const std::string& call) {
    if (std::string why = adapter_kit::check_body_desc(desc, call); !why.empty()) return fail(std::move(why));
    std::vector<Part> parts;
    if (std::string why = make_parts(desc, parts); !why.empty()) return fail(adapter_kit::body_error(call, desc, why));
    return create(desc, std::move(parts));
  }

  // A tracked static geom with its material.
  BodyId add_static(dGeomID g, const Material& material) {
    material_by_geom[g] = material;
    Slot slot;
    slot.static_geom = g;
    slot.owned = true;
    slot.material = material;
    slot.created_step = step_count;
    const BodyId id = slots.insert(std::move(slot));
    slot_by_static_geom[g] = id.index;
    return id;
  }

  void destroy_slot(BodyId id) {
    Slot& slot = *slots.find(id);
    for (Part& part : slot.parts) {
      shape_by_geom.erase(part.geom);
      dGeomDestroy(part.geom);
    }
    slot.parts.clear();
    if (slot.static_geom) {
      slot_by_static_geom.erase(slot.static_geom);
      material_by_geom.erase(slot.static_geom);
      dGeomDestroy(slot.static_geom);
    }
    if (slot.body) {
      if (slot.owned) dBodyDestroy(slot.body);
      slot_by_body.erase(slot.body);
    }
    const std::uint32_t index = id.index;
    for (auto it = blocked_pairs.begin(); it != blocked_pairs.end();) {
      const std::uint64_t key = it->first;
      it = (key >> 32) == index || (key & 0xffffffffu) == index ? blocked_pairs.erase(it) : std::next(it);
    }
    slots.erase(id);
  }

  int slot_index(dBodyID body) const {
    if (!body) return -1;
    const auto it = slot_by_body.find(body);
    return it == slot_by_body.end() ? -1 : int(it->second);
  }

  BodyId id_of(int index) const { return index < 0 ? BodyId{} : slots.id_of(std::uint32_t(index)); }

  // The id a contact reports for a geom: its tracked body's, a static helper's, else invalid.
  BodyId reported_id(int index, dGeomID geom) const {
    if (index >= 0) return id_of(index);
    const auto it = slot_by_static_geom.find(geom);
    return it == slot_by_static_geom.end() ? BodyId{} : slots.id_of(it->second);
  }

  Material material_of(dGeomID geom) const {
    const auto it = material_by_geom.find(geom);
    return it == material_by_geom.end() ? Material{} : it->second;
  }

  // --- contacts --------------------------------------------------------------------------------

  bool sibling_blocked(int i1, int i2) {
    if (i1 < 0 || i2 < 0) return false;
    const Slot &s1 = slots.at(std::uint32_t(i1)), &s2 = slots.at(std::uint32_t(i2));
    if (s1.sibling_group == 0 || s1.sibling_group != s2.sibling_group) return false;
    const std::uint64_t key = pair_key(std::uint32_t(i1), std::uint32_t(i2));
    if (const auto it = blocked_pairs.find(key); it != blocked_pairs.end()) {
      it->second = step_count;
      return true;
    }
    if (step_count != std::max(s1.created_step, s2.created_step)) return false;  // met later: collide
    blocked_pairs.emplace(key, step_count);
    return true;
  }

  int find_contacts(dGeomID o1, dGeomID o2) {
    const int c1 = dGeomGetClass(o1), c2 = dGeomGetClass(o2);
    auto shape_of = [&](dGeomID g, int cls, detail::ConvexPolyhedron& box) -> const detail::ConvexPolyhedron* {
      if (cls == dConvexClass) {
        const auto it = shape_by_geom.find(g);
        return it == shape_by_geom.end() ? nullptr : it->second;  // a user's convex: its arrays are unknown
      }
      if (cls == dBoxClass) {
        dVector3 lengths;
        dGeomBoxGetLengths(g, lengths);
        detail::make_box(Eigen::Vector3d(lengths[0], lengths[1], lengths[2]) / 2, box);
        return &box;
      }
      return nullptr;
    };
    if (c1 == dConvexClass || c2 == dConvexClass) {
      const detail::ConvexPolyhedron* p1 = shape_of(o1, c1, box_a);
      const detail::ConvexPolyhedron* p2 = p1 ? shape_of(o2, c2, box_b) : nullptr;
      if (p1 && p2) return convex_contact.collide(*p1, placement_of(o1), o1, *p2, placement_of(o2), o2, raw, kMaxRawContacts);
    }
    return dCollide(o1, o2, kMaxRawContacts, raw, int(sizeof(dContactGeom)));
  }

  int collide(dGeomID o1, dGeomID o2) {
    if (!o1 || !o2 || dGeomIsSpace(o1) || dGeomIsSpace(o2)) return 0;
    dBodyID b1 = dGeomGetBody(o1), b2 = dGeomGetBody(o2);
    if (b1 == b2) return 0;  // two static geoms, or one body
    if (b1 && b2 && dAreConnectedExcluding(b1, b2, dJointTypeContact)) return 0;
    int i1 = slot_index(b1), i2 = slot_index(b2);
    if (i1 >= 0 && i2 >= 0 && slots.at(std::uint32_t(i1)).small_debris && slots.at(std::uint32_t(i2)).small_debris) return 0;
    if (sibling_blocked(i1, i2)) return 0;
    // Body 1 of the joint is the one reported as a: tracked if either is, and never null (so ODE
    // does not reverse the joint and f1 is the force on a).
    if ((i1 < 0 && i2 >= 0) || !b1) {
      std::swap(o1, o2);
      std::swap(b1, b2);
      std::swap(i1, i2);
    }
    int n = find_contacts(o1, o2);
    if (n <= 0) return 0;
    n = detail::reduce_contacts(raw, n, kMaxContactsPerPair);

    const Material m1 = i1 >= 0 ? slots.at(std::uint32_t(i1)).material : material_of(o1);
    const Material m2 = i2 >= 0 ? slots.at(std::uint32_t(i2)).material : material_of(o2);
    dContact contact{};
    contact.surface.mode = dContactApprox1;
    contact.surface.mu = std::sqrt(m1.friction * m2.friction);
    const double bounce = std::max(m1.restitution, m2.restitution);
    if (bounce > 0) {
      contact.surface.mode |= dContactBounce;
      contact.surface.bounce = bounce;
      contact.surface.bounce_vel = kBounceVelocity;
    }
    const bool record = i1 >= 0 || i2 >= 0;
    const BodyId a = record ? reported_id(i1, o1) : BodyId{}, b = record ? reported_id(i2, o2) : BodyId{};
    const double inv1 = inverse_mass(b1), inv2 = inverse_mass(b2);
    const int mode = contact.surface.mode;
    for (int k = 0; k < n; ++k) {
      contact.geom = raw[k];
      // Friction's first axis along the sliding velocity: ODE's friction pyramid then bounds the
      // sliding friction by mu·N exactly (with its default axes a diagonal slide would get √2 mu·N).
      const Eigen::Vector3d normal(raw[k].normal[0], raw[k].normal[1], raw[k].normal[2]);
      Eigen::Vector3d slip = point_velocity(b1, raw[k].pos) - point_velocity(b2, raw[k].pos);
      slip -= slip.dot(normal) * normal;
      contact.surface.mode = mode;
      if (slip.norm() > kSlipVelocity) {
        slip.normalize();
        contact.surface.mode |= dContactFDir1;
        for (int i = 0; i < 3; ++i) contact.fdir1[i] = slip[i];
      }
      dJointID joint = dJointCreateContact(world, group, &contact);
      dJointAttach(joint, b1, b2);
      ++joints_this_step;
      if (!record) continue;
      if (feedback_used == feedback_pool.size()) feedback_pool.emplace_back();
      dJointFeedback* fb = &feedback_pool[feedback_used++];
      *fb = dJointFeedback{};  // a joint the solver skips reports nothing
      dJointSetFeedback(joint, fb);
      const dContactGeom& g = raw[k];
      pending.push_back(
          {fb, a, b, inv1, inv2, Eigen::Vector3d(g.pos[0], g.pos[1], g.pos[2]), Eigen::Vector3d(g.normal[0], g.normal[1], g.normal[2])});
    }
    return n;
  }

  void after_step(double dt) {
    if (std::isfinite(dt) && dt > 0) step_size = dt;
    for (const PendingContact& c : pending) {
      const Eigen::Vector3d impulse = Eigen::Vector3d(c.feedback->f1[0], c.feedback->f1[1], c.feedback->f1[2]) * dt;
      if (impulse.squaredNorm() > 0 && impulse.allFinite())
        events.push_back({c.a, c.b, c.inverse_mass_a, c.inverse_mass_b, c.point, c.normal, impulse, steps_since_clear});
    }
    pending.clear();
    feedback_used = 0;
    joints_this_step = 0;
    for (auto it = blocked_pairs.begin(); it != blocked_pairs.end();)  // not seen: came apart
      it = it->second != step_count ? blocked_pairs.erase(it) : std::next(it);
    ++step_count;
    ++steps_since_clear;
    if (owns_group) dJointGroupEmpty(group);
  }

  // Geom pairs, and geoms against nested spaces; the insides of nested spaces are collide_space's.
  static void near_callback(void* self, dGeomID o1, dGeomID o2) {
    if (dGeomIsSpace(o1) || dGeomIsSpace(o2))
      dSpaceCollide2(o1, o2, self, &near_callback);
    else
      static_cast<Impl*>(self)->guarded_collide(o1, o2);
  }

  // collide() for ODE's callbacks: nothing may unwind through dSpaceCollide (an allocation
  // failure drops the pair's contacts and says so in last_error).
  int guarded_collide(dGeomID o1, dGeomID o2) {
    try {
      return collide(o1, o2);
    } catch (const std::exception& e) {
      fail(std::string("collide: the contacts of a geom pair were lost: ") + e.what());
      return 0;
    }
  }

  void collide_space(dSpaceID s) {
    dSpaceCollide(s, this, &near_callback);
    for (int i = 0, n = dSpaceGetNumGeoms(s); i < n; ++i)
      if (dGeomID g = dSpaceGetGeom(s, i); dGeomIsSpace(g)) collide_space(dSpaceID(g));
  }

  void step(double dt) {
    collide_space(space);
    {
      std::lock_guard<std::mutex> lock(g_solver_mutex);
      if (joints_this_step <= solver.max_dantzig_contacts)
        dantzig_step(dt);
      else
        quick_step(world, dt, solver.quick_step_iterations);
    }
    after_step(dt);
    if (!owns_group) dJointGroupEmpty(group);  // after_step empties the adapter's own group
  }

  void snapshot_space(dSpaceID s) {
    for (int i = 0, n = dSpaceGetNumGeoms(s); i < n; ++i) {
      dGeomID g = dSpaceGetGeom(s, i);
      if (dGeomIsSpace(g)) {
        snapshot_space(dSpaceID(g));
        continue;
      }
      dBodyID b = dGeomGetBody(g);
      if (!b) continue;
      Snapshot snap;
      snap.body = b;
      std::copy_n(dBodyGetPosition(b), 3, snap.position);
      std::copy_n(dBodyGetQuaternion(b), 4, snap.quaternion);
      std::copy_n(dBodyGetLinearVel(b), 3, snap.linear);
      std::copy_n(dBodyGetAngularVel(b), 3, snap.angular);
      std::copy_n(dBodyGetForce(b), 3, snap.force);
      std::copy_n(dBodyGetTorque(b), 3, snap.torque);
      snapshots.push_back(snap);
    }
  }

  void dantzig_step(double dt) {
    snapshots.clear();
    snapshot_space(space);  // a body with several geoms is saved more than once: harmless
    g_lcp_failed = false;
    g_previous_handler = dGetMessageHandler();
    dSetMessageHandler(&lcp_message_handler);
    dWorldStep(world, dt);
    dSetMessageHandler(g_previous_handler);
    if (!g_lcp_failed) return;
    ++lcp_fallbacks;
    for (const Snapshot& snap : snapshots) {
      dBodySetPosition(snap.body, snap.position[0], snap.position[1], snap.position[2]);
      dBodySetQuaternion(snap.body, snap.quaternion);
      dBodySetLinearVel(snap.body, snap.linear[0], snap.linear[1], snap.linear[2]);
      dBodySetAngularVel(snap.body, snap.angular[0], snap.angular[1], snap.angular[2]);
      dBodySetForce(snap.body, snap.force[0], snap.force[1], snap.force[2]);
      dBodySetTorque(snap.body, snap.torque[0], snap.torque[1], snap.torque[2]);
    }
    quick_step(world, dt, solver.quick_step_iterations);
  }
};

// --- OdeWorld ------------------------------------------------------------------------------------

OdeWorld::OdeWorld(dWorldID world, dSpaceID space, dJointGroupID contact_group) : impl_(std::make_unique<Impl>(world, space, contact_group, false)) {}

std::unique_ptr<OdeWorld> OdeWorld::make_default(const Eigen::Vector3d& gravity) {
  acquire_ode();  // before dWorldCreate; the OdeWorld takes its own share below
  dWorldID world = dWorldCreate();
  dWorldSetGravity(world, gravity.x(), gravity.y(), gravity.z());
  dWorldSetERP(world, kDefaultErp);
  dWorldSetCFM(world, kDefaultCfm);
  dWorldSetContactMaxCorrectingVel(world, kDefaultMaxCorrectingVelocity);
  dWorldSetContactSurfaceLayer(world, 0);
  // A stepping implementation of its own: without one ODE steps every world with one process-wide
  // self-threaded job list, and two worlds stepped at once in two threads abort in ReleaseAJob
  // (seen with drop_benchmark --jobs 2).
  dThreadingImplementationID threading = dThreadingAllocateSelfThreadedImplementation();
  dWorldSetStepThreadingImplementation(world, dThreadingImplementationGetFunctions(threading), threading);
  std::unique_ptr<OdeWorld> result(new OdeWorld(world, dHashSpaceCreate(nullptr), nullptr));
  result->impl_->owns_world = true;
  result->impl_->threading = threading;
  release_ode();
  return result;
}

OdeWorld::~OdeWorld() = default;

void OdeWorld::set_body_settings(const BodySettings& settings) { impl_->settings = settings; }
const OdeWorld::BodySettings& OdeWorld::body_settings() const { return impl_->settings; }
const std::string& OdeWorld::last_error() const { return impl_->error; }

BodyId OdeWorld::create_body(const RigidBodyDesc& desc) { return impl_->create_checked(desc, "create_body"); }

void OdeWorld::create_bodies(const RigidBodyDesc* descs, std::size_t count, BodyId remove, BodyId* out) {
  Impl& s = *impl_;
  destroy_body(remove);
  s.slots.reserve(count);
  const std::size_t bodies = s.slot_by_body.size() + count;
  if (double(bodies) > s.slot_by_body.max_load_factor() * double(s.slot_by_body.bucket_count())) s.slot_by_body.reserve(2 * bodies);
  for (std::size_t i = 0; i < count; ++i) out[i] = s.create_checked(descs[i], "create_bodies[" + std::to_string(i) + "]");
}

void OdeWorld::destroy_body(BodyId id) {
  if (impl_->slots.find(id)) impl_->destroy_slot(id);
}

std::optional<BodyState> OdeWorld::body_state(BodyId id) const {
  const Slot* slot = impl_->slots.find(id);
  if (!slot) return std::nullopt;
  BodyState s;
  if (!slot->body) {                                        // a static helper
    if (dGeomGetClass(slot->static_geom) != dPlaneClass) {  // planes are not placeable
      const dReal* x = dGeomGetPosition(slot->static_geom);
      dQuaternion q;
      dGeomGetQuaternion(slot->static_geom, q);
      s.position = {x[0], x[1], x[2]};
      s.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    }
    s.asleep = true;
    return s;
  }
  const dReal* x = dBodyGetPosition(slot->body);
  const dReal* q = dBodyGetQuaternion(slot->body);  // w, x, y, z
  const dReal* v = dBodyGetLinearVel(slot->body);
  const dReal* w = dBodyGetAngularVel(slot->body);
  s.position = {x[0], x[1], x[2]};
  s.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  s.linear_velocity = {v[0], v[1], v[2]};
  s.angular_velocity = {w[0], w[1], w[2]};
  if (!dBodyIsKinematic(slot->body)) {
    dMass m;
    dBodyGetMass(slot->body, &m);
    s.mass = m.mass;
    s.principal_inertia = {m.I[0], m.I[5], m.I[10]};  // dMatrix3 is 3x4
  }
  s.asleep = !dBodyIsEnabled(slot->body);
  return s;
}

ContactEvents OdeWorld::contact_events() const { return {impl_->events.data(), impl_->events.size()}; }

void OdeWorld::clear_contact_events() {
  impl_->events.clear();
  impl_->steps_since_clear = 0;
}

Eigen::Vector3d OdeWorld::gravity() const {
  dVector3 g;
  dWorldGetGravity(impl_->world, g);
  return {g[0], g[1], g[2]};
}

double OdeWorld::step_size() const { return impl_->step_size; }

int OdeWorld::collide(dGeomID o1, dGeomID o2) { return impl_->guarded_collide(o1, o2); }

void OdeWorld::after_step(double dt) {
  try {
    impl_->after_step(dt);
  } catch (const std::exception& e) {  // the user's step loop gets last_error, not an exception
    impl_->fail(std::string("after_step: the step's events were lost: ") + e.what());
  }
}

void OdeWorld::step(double dt) {
  if (!(std::isfinite(dt) && dt > 0)) {
    impl_->fail("step: dt " + adapter_kit::format_number(dt) + " s is not positive and finite");
    return;
  }
  try {
    impl_->step(dt);
  } catch (const std::exception& e) {  // collide and after_step catch their own; this is the rest
    impl_->fail(std::string("step: ") + e.what());
  }
}

void OdeWorld::set_step_solver(const StepSolver& solver) { impl_->solver = solver; }
const OdeWorld::StepSolver& OdeWorld::step_solver() const { return impl_->solver; }
int OdeWorld::lcp_fallbacks() const { return impl_->lcp_fallbacks; }

BodyId OdeWorld::adopt(dBodyID body, double friction, double restitution) {
  Impl& s = *impl_;
  if (!body) return s.fail("adopt: the body is null");
  if (dBodyGetWorld(body) != s.world) return s.fail("adopt: the body belongs to another dWorldID");
  if (!valid_material(friction, restitution))
    return s.fail("adopt: friction " + adapter_kit::format_number(friction) + " must be finite and >= 0, restitution " +
                  adapter_kit::format_number(restitution) + " in [0, 1]");
  if (const int existing = s.slot_index(body); existing >= 0) return s.id_of(existing);
  Slot slot;
  slot.body = body;
  slot.owned = false;
  slot.material = {friction, restitution};
  slot.created_step = s.step_count;
  const BodyId id = s.slots.insert(std::move(slot));
  s.slot_by_body[body] = id.index;
  return id;
}

BodyId OdeWorld::add_ground_plane(const Eigen::Vector3d& normal, double offset, double friction, double restitution) {
  Impl& s = *impl_;
  if (!normal.allFinite() || !(normal.norm() > 0) || !std::isfinite(offset))
    return s.fail("add_ground_plane: the normal " + adapter_kit::format_vector(normal) + " must be non-zero and finite, the offset " +
                  adapter_kit::format_number(offset) + " m finite");
  if (!valid_material(friction, restitution))
    return s.fail("add_ground_plane: friction " + adapter_kit::format_number(friction) + " must be finite and >= 0, restitution " +
                  adapter_kit::format_number(restitution) + " in [0, 1]");
  const Eigen::Vector3d n = normal.normalized();
  return s.add_static(dCreatePlane(s.space, n.x(), n.y(), n.z(), offset), {friction, restitution});
}

BodyId OdeWorld::add_static_box(const Eigen::Vector3d& half_extents, const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation,
                                double friction, double restitution) {
  Impl& s = *impl_;
  if (!half_extents.allFinite() || !(half_extents.minCoeff() > 0) || !position.allFinite() || !orientation.coeffs().allFinite() ||
      !(orientation.norm() > 0))
    return s.fail("add_static_box: half extents " + adapter_kit::format_vector(half_extents) + " m must be positive and finite, the position " +
                  adapter_kit::format_vector(position) + " m and orientation finite (the orientation non-zero)");
  if (!valid_material(friction, restitution))
    return s.fail("add_static_box: friction " + adapter_kit::format_number(friction) + " must be finite and >= 0, restitution " +
                  adapter_kit::format_number(restitution) + " in [0, 1]");
  dGeomID g = dCreateBox(s.space, 2 * half_extents.x(), 2 * half_extents.y(), 2 * half_extents.z());
  dGeomSetPosition(g, position.x(), position.y(), position.z());
  const Eigen::Quaterniond q = orientation.normalized();
  const dQuaternion dq = {q.w(), q.x(), q.y(), q.z()};
  dGeomSetQuaternion(g, dq);
  return s.add_static(g, {friction, restitution});
}

void OdeWorld::set_material(dGeomID geom, double friction, double restitution) {
  Impl& s = *impl_;
  if (!geom) {
    s.fail("set_material: the geom is null");
    return;
  }
  if (!valid_material(friction, restitution)) {
    s.fail("set_material: friction " + adapter_kit::format_number(friction) + " must be finite and >= 0, restitution " +
           adapter_kit::format_number(restitution) + " in [0, 1]");
    return;
  }
  s.material_by_geom[geom] = {friction, restitution};
  if (const auto it = s.slot_by_static_geom.find(geom); it != s.slot_by_static_geom.end()) s.slots.at(it->second).material = {friction, restitution};
}

dBodyID OdeWorld::body(BodyId id) const {
  const Slot* slot = impl_->slots.find(id);
  return slot ? slot->body : nullptr;
}

dGeomID OdeWorld::geom(BodyId id) const {
  const Slot* slot = impl_->slots.find(id);
  return slot ? slot->static_geom : nullptr;
}

std::size_t OdeWorld::body_count() const { return impl_->slots.size(); }
dWorldID OdeWorld::world() const { return impl_->world; }
dSpaceID OdeWorld::space() const { return impl_->space; }
dJointGroupID OdeWorld::contact_group() const { return impl_->group; }

}  // namespace fracture::ode
