#include "fracture/ode/ode_world.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <mutex>

#include "check_hull.hpp"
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

std::uint64_t pair_key(std::uint32_t i, std::uint32_t j) {
  return (std::uint64_t(std::min(i, j)) << 32) | std::max(i, j);
}

}  // namespace

OdeWorld::OdeWorld(dWorldID world, dSpaceID space, dJointGroupID contact_group)
    : OdeWorld(world, space, contact_group, false) {}

OdeWorld::OdeWorld(dWorldID world, dSpaceID space, dJointGroupID group, bool owns_world)
    : world_(world),
      space_(space),
      group_(group),
      owns_world_(owns_world),
      convex_contact_(std::make_unique<detail::ConvexContact>()),
      box_a_(std::make_unique<detail::ConvexPolyhedron>()),
      box_b_(std::make_unique<detail::ConvexPolyhedron>()) {
  acquire_ode();
  if (!group_) {
    group_ = dJointGroupCreate(0);
    owns_group_ = true;
  }
}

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
  std::unique_ptr<OdeWorld> result(new OdeWorld(world, dHashSpaceCreate(nullptr), nullptr, true));
  result->threading_ = threading;
  release_ode();
  return result;
}

OdeWorld::~OdeWorld() {
  for (std::uint32_t i = 0; i < slots_.size(); ++i)
    if (slots_[i].body) destroy_slot(i);
  for (dGeomID g : static_geoms_) dGeomDestroy(g);
  if (owns_group_) dJointGroupDestroy(group_);
  if (owns_world_) {
    dSpaceDestroy(space_);
    dWorldDestroy(world_);
    if (threading_) dThreadingFreeImplementation(threading_);
  }
  release_ode();
}

// --- bodies ------------------------------------------------------------------------------------

BodyId OdeWorld::fail(const char* why) {
  error_ = std::string("create_body: ") + why;
  return {};
}

// The polyhedra of a description's parts and ready hulls, with their offsets; nullptr or why not.
const char* OdeWorld::make_parts(const RigidBodyDesc& desc, std::vector<Part>& parts) {
  parts.reserve(desc.parts.size() + desc.hulls.size());
  auto add_cloud = [&](const std::vector<Eigen::Vector3d>& cloud) -> const char* {
    Part part;
    auto hull = detail::make_convex_hull(cloud, part.offset, kMaxHullVertices);
    if (!hull) return "a part has fewer than 4 points, a non-finite point or a flat hull";
    part.shape = std::make_unique<detail::ConvexPolyhedron>(std::move(*hull));
    parts.push_back(std::move(part));
    return nullptr;
  };
  for (const auto& cloud : desc.parts)
    if (const char* why = add_cloud(cloud)) return why;
  for (const ConvexHull& hull : desc.hulls) {
    if (hull.margin != 0) {  // shrunk for an engine with margins: its polytope's vertices as a part
      const char* why = adapter_detail::hull_error(hull);
      if (!why) why = add_cloud(hull.vertices);
      if (why) return why;
      continue;
    }
    Part part;
    part.shape = std::make_unique<detail::ConvexPolyhedron>();
    if (const char* why = detail::make_convex_polyhedron(hull, *part.shape, part.offset)) return why;
    parts.push_back(std::move(part));
  }
  return nullptr;
}

BodyId OdeWorld::create_body(const RigidBodyDesc& desc) {
  const auto& I = desc.principal_inertia;
  if (desc.parts.empty() && desc.hulls.empty()) return fail("no parts and no hulls");
  if (!(std::isfinite(desc.mass) && desc.mass > 0) || !I.allFinite() || !(I.minCoeff() > 0))
    return fail("mass and principal inertia must be positive and finite");
  if (!desc.position.allFinite() || !desc.linear_velocity.allFinite() || !desc.angular_velocity.allFinite() ||
      !desc.orientation.coeffs().allFinite() || !(desc.orientation.norm() > 0))
    return fail("pose and velocities must be finite");
  if (!valid_material(desc.friction, desc.restitution)) return fail("friction must be >= 0, restitution in [0, 1]");
  std::vector<Part> parts;
  if (const char* why = make_parts(desc, parts)) return fail(why);

  dBodyID body = dBodyCreate(world_);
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
    for (unsigned v = 0; v < part.shape->vertex_count(); ++v)
      radius = std::max(radius, (part.offset + part.shape->vertex(v)).norm());
  set_sleeping(body, settings_, radius);
  for (Part& part : parts) {
    const detail::ConvexPolyhedron& s = *part.shape;
    part.geom = dCreateConvex(space_, s.planes.data(), s.face_count(), s.points.data(), s.vertex_count(),
                              s.polygons.data());
    dGeomSetBody(part.geom, body);
    dGeomSetOffsetPosition(part.geom, part.offset.x(), part.offset.y(), part.offset.z());
    shape_by_geom_[part.geom] = &s;
  }

  const std::uint32_t index = allocate_slot();
  Slot& slot = slots_[index];
  slot.body = body;
  slot.owned = true;
  slot.parts = std::move(parts);
  slot.material = {desc.friction, desc.restitution};
  slot.sibling_group = desc.sibling_group;
  slot.created_step = step_count_;
  slot.small_debris = desc.small_debris;
  slot_by_body_[body] = index;
  return {index, slot.generation};
}

void OdeWorld::create_bodies(const RigidBodyDesc* descs, std::size_t count, BodyId remove, BodyId* out) {
  destroy_body(remove);
  const std::size_t bodies = slot_by_body_.size() + count;
  if (slots_.capacity() < bodies) slots_.reserve(std::max(bodies, 2 * slots_.capacity()));
  if (double(bodies) > slot_by_body_.max_load_factor() * double(slot_by_body_.bucket_count()))
    slot_by_body_.reserve(2 * bodies);
  for (std::size_t i = 0; i < count; ++i) out[i] = create_body(descs[i]);
}

// A free slot (its generation already moved on when it was freed), or a new one.
std::uint32_t OdeWorld::allocate_slot() {
  if (free_slots_.empty()) {
    slots_.emplace_back();
    return std::uint32_t(slots_.size() - 1);
  }
  const std::uint32_t index = free_slots_.back();
  free_slots_.pop_back();
  return index;
}

BodyId OdeWorld::adopt(dBodyID body, double friction, double restitution) {
  if (!body || dBodyGetWorld(body) != world_ || !valid_material(friction, restitution)) return {};
  if (const int existing = slot_index(body); existing >= 0) return id_of(existing);
  const std::uint32_t index = allocate_slot();
  Slot& slot = slots_[index];
  slot.body = body;
  slot.owned = false;
  slot.material = {friction, restitution};
  slot.sibling_group = 0;
  slot.small_debris = false;
  slot.created_step = step_count_;
  slot_by_body_[body] = index;
  return {index, slot.generation};
}

void OdeWorld::destroy_body(BodyId id) {
  if (find(id)) destroy_slot(id.index);
}

void OdeWorld::destroy_slot(std::uint32_t index) {
  Slot& slot = slots_[index];
  for (Part& part : slot.parts) {
    shape_by_geom_.erase(part.geom);
    dGeomDestroy(part.geom);
  }
  slot.parts.clear();
  if (slot.owned) dBodyDestroy(slot.body);
  slot_by_body_.erase(slot.body);
  for (auto it = blocked_pairs_.begin(); it != blocked_pairs_.end();) {
    const std::uint64_t key = it->first;
    it = (key >> 32) == index || (key & 0xffffffffu) == index ? blocked_pairs_.erase(it) : std::next(it);
  }
  slot.body = nullptr;
  slot.owned = false;
  slot.sibling_group = 0;
  if (++slot.generation == 0) slot.generation = 1;  // 0 means invalid
  free_slots_.push_back(index);
}

const OdeWorld::Slot* OdeWorld::find(BodyId id) const {
  if (!id.valid() || id.index >= slots_.size()) return nullptr;
  const Slot& slot = slots_[id.index];
  return slot.body && slot.generation == id.generation ? &slot : nullptr;
}

int OdeWorld::slot_index(dBodyID body) const {
  if (!body) return -1;
  const auto it = slot_by_body_.find(body);
  return it == slot_by_body_.end() ? -1 : int(it->second);
}

BodyId OdeWorld::id_of(int index) const {
  return index < 0 ? BodyId{} : BodyId{std::uint32_t(index), slots_[std::size_t(index)].generation};
}

dBodyID OdeWorld::body(BodyId id) const {
  const Slot* slot = find(id);
  return slot ? slot->body : nullptr;
}

std::optional<BodyState> OdeWorld::body_state(BodyId id) const {
  const Slot* slot = find(id);
  if (!slot) return std::nullopt;
  BodyState s;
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

Eigen::Vector3d OdeWorld::gravity() const {
  dVector3 g;
  dWorldGetGravity(world_, g);
  return {g[0], g[1], g[2]};
}

// --- static geoms ------------------------------------------------------------------------------

dGeomID OdeWorld::add_ground_plane(const Eigen::Vector3d& normal, double offset, double friction, double restitution) {
  if (!normal.allFinite() || !(normal.norm() > 0) || !std::isfinite(offset) || !valid_material(friction, restitution))
    return nullptr;
  const Eigen::Vector3d n = normal.normalized();
  dGeomID g = dCreatePlane(space_, n.x(), n.y(), n.z(), offset);
  static_geoms_.push_back(g);
  material_by_geom_[g] = {friction, restitution};
  return g;
}

dGeomID OdeWorld::add_static_box(const Eigen::Vector3d& half_extents, const Eigen::Vector3d& position,
                                 const Eigen::Quaterniond& orientation, double friction, double restitution) {
  if (!half_extents.allFinite() || !(half_extents.minCoeff() > 0) || !position.allFinite() ||
      !orientation.coeffs().allFinite() || !(orientation.norm() > 0) || !valid_material(friction, restitution))
    return nullptr;
  dGeomID g = dCreateBox(space_, 2 * half_extents.x(), 2 * half_extents.y(), 2 * half_extents.z());
  dGeomSetPosition(g, position.x(), position.y(), position.z());
  const Eigen::Quaterniond q = orientation.normalized();
  const dQuaternion dq = {q.w(), q.x(), q.y(), q.z()};
  dGeomSetQuaternion(g, dq);
  static_geoms_.push_back(g);
  material_by_geom_[g] = {friction, restitution};
  return g;
}

void OdeWorld::set_material(dGeomID geom, double friction, double restitution) {
  if (geom && valid_material(friction, restitution)) material_by_geom_[geom] = {friction, restitution};
}

OdeWorld::Material OdeWorld::material_of(dGeomID geom) const {
  const auto it = material_by_geom_.find(geom);
  return it == material_by_geom_.end() ? Material{} : it->second;
}

// --- contacts ----------------------------------------------------------------------------------

bool OdeWorld::sibling_blocked(int i1, int i2) {
  if (i1 < 0 || i2 < 0) return false;
  const Slot &s1 = slots_[std::size_t(i1)], &s2 = slots_[std::size_t(i2)];
  if (s1.sibling_group == 0 || s1.sibling_group != s2.sibling_group) return false;
  const std::uint64_t key = pair_key(std::uint32_t(i1), std::uint32_t(i2));
  if (const auto it = blocked_pairs_.find(key); it != blocked_pairs_.end()) {
    it->second = step_count_;
    return true;
  }
  if (step_count_ != std::max(s1.created_step, s2.created_step)) return false;  // met later: collide
  blocked_pairs_.emplace(key, step_count_);
  return true;
}

int OdeWorld::find_contacts(dGeomID o1, dGeomID o2) {
  const int c1 = dGeomGetClass(o1), c2 = dGeomGetClass(o2);
  auto shape_of = [&](dGeomID g, int cls, detail::ConvexPolyhedron& box) -> const detail::ConvexPolyhedron* {
    if (cls == dConvexClass) {
      const auto it = shape_by_geom_.find(g);
      return it == shape_by_geom_.end() ? nullptr : it->second;  // a user's convex: its arrays are unknown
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
    const detail::ConvexPolyhedron* p1 = shape_of(o1, c1, *box_a_);
    const detail::ConvexPolyhedron* p2 = p1 ? shape_of(o2, c2, *box_b_) : nullptr;
    if (p1 && p2)
      return convex_contact_->collide(*p1, placement_of(o1), o1, *p2, placement_of(o2), o2, raw_, kMaxRawContacts);
  }
  return dCollide(o1, o2, kMaxRawContacts, raw_, int(sizeof(dContactGeom)));
}

int OdeWorld::collide(dGeomID o1, dGeomID o2) {
  if (!o1 || !o2 || dGeomIsSpace(o1) || dGeomIsSpace(o2)) return 0;
  dBodyID b1 = dGeomGetBody(o1), b2 = dGeomGetBody(o2);
  if (b1 == b2) return 0;  // two static geoms, or one body
  if (b1 && b2 && dAreConnectedExcluding(b1, b2, dJointTypeContact)) return 0;
  int i1 = slot_index(b1), i2 = slot_index(b2);
  if (i1 >= 0 && i2 >= 0 && slots_[std::size_t(i1)].small_debris && slots_[std::size_t(i2)].small_debris) return 0;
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
  n = detail::reduce_contacts(raw_, n, kMaxContactsPerPair);

  const Material m1 = i1 >= 0 ? slots_[std::size_t(i1)].material : material_of(o1);
  const Material m2 = i2 >= 0 ? slots_[std::size_t(i2)].material : material_of(o2);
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
  const double inv1 = inverse_mass(b1), inv2 = inverse_mass(b2);
  const int mode = contact.surface.mode;
  for (int k = 0; k < n; ++k) {
    contact.geom = raw_[k];
    // Friction's first axis along the sliding velocity: ODE's friction pyramid then bounds the
    // sliding friction by mu·N exactly (with its default axes a diagonal slide would get √2 mu·N).
    const Eigen::Vector3d normal(raw_[k].normal[0], raw_[k].normal[1], raw_[k].normal[2]);
    Eigen::Vector3d slip = point_velocity(b1, raw_[k].pos) - point_velocity(b2, raw_[k].pos);
    slip -= slip.dot(normal) * normal;
    contact.surface.mode = mode;
    if (slip.norm() > kSlipVelocity) {
      slip.normalize();
      contact.surface.mode |= dContactFDir1;
      for (int i = 0; i < 3; ++i) contact.fdir1[i] = slip[i];
    }
    dJointID joint = dJointCreateContact(world_, group_, &contact);
    dJointAttach(joint, b1, b2);
    ++joints_this_step_;
    if (!record) continue;
    if (feedback_used_ == feedback_pool_.size()) feedback_pool_.emplace_back();
    dJointFeedback* fb = &feedback_pool_[feedback_used_++];
    *fb = dJointFeedback{};  // a joint the solver skips reports nothing
    dJointSetFeedback(joint, fb);
    const dContactGeom& g = raw_[k];
    pending_.push_back({fb, id_of(i1), id_of(i2), inv1, inv2, Eigen::Vector3d(g.pos[0], g.pos[1], g.pos[2]),
                        Eigen::Vector3d(g.normal[0], g.normal[1], g.normal[2])});
  }
  return n;
}

void OdeWorld::after_step(double dt) {
  if (std::isfinite(dt) && dt > 0) step_size_ = dt;
  for (const PendingContact& c : pending_) {
    const Eigen::Vector3d impulse = Eigen::Vector3d(c.feedback->f1[0], c.feedback->f1[1], c.feedback->f1[2]) * dt;
    if (impulse.squaredNorm() > 0 && impulse.allFinite())
      events_.push_back({c.a, c.b, c.inverse_mass_a, c.inverse_mass_b, c.point, c.normal, impulse, steps_since_clear_});
  }
  pending_.clear();
  feedback_used_ = 0;
  joints_this_step_ = 0;
  for (auto it = blocked_pairs_.begin(); it != blocked_pairs_.end();)  // not seen: came apart
    it = it->second != step_count_ ? blocked_pairs_.erase(it) : std::next(it);
  ++step_count_;
  ++steps_since_clear_;
  if (owns_group_) dJointGroupEmpty(group_);
}

void OdeWorld::clear_contact_events() {
  events_.clear();
  steps_since_clear_ = 0;
}

// Geom pairs, and geoms against nested spaces; the insides of nested spaces are collide_space's.
void OdeWorld::near_callback(void* self, dGeomID o1, dGeomID o2) {
  if (dGeomIsSpace(o1) || dGeomIsSpace(o2))
    dSpaceCollide2(o1, o2, self, &near_callback);
  else
    static_cast<OdeWorld*>(self)->collide(o1, o2);
}

void OdeWorld::collide_space(dSpaceID space) {
  dSpaceCollide(space, this, &near_callback);
  for (int i = 0, n = dSpaceGetNumGeoms(space); i < n; ++i)
    if (dGeomID g = dSpaceGetGeom(space, i); dGeomIsSpace(g)) collide_space(dSpaceID(g));
}

void OdeWorld::step(double dt) {
  if (!(std::isfinite(dt) && dt > 0)) return;
  collide_space(space_);
  {
    std::lock_guard<std::mutex> lock(g_solver_mutex);
    if (joints_this_step_ <= solver_.max_dantzig_contacts)
      dantzig_step(dt);
    else
      quick_step(world_, dt, solver_.quick_step_iterations);
  }
  after_step(dt);
  if (!owns_group_) dJointGroupEmpty(group_);  // after_step empties the adapter's own group
}

namespace {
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
}  // namespace

void OdeWorld::snapshot_space(dSpaceID space) {
  for (int i = 0, n = dSpaceGetNumGeoms(space); i < n; ++i) {
    dGeomID g = dSpaceGetGeom(space, i);
    if (dGeomIsSpace(g)) {
      snapshot_space(dSpaceID(g));
      continue;
    }
    dBodyID b = dGeomGetBody(g);
    if (!b) continue;
    Snapshot s;
    s.body = b;
    std::copy_n(dBodyGetPosition(b), 3, s.position);
    std::copy_n(dBodyGetQuaternion(b), 4, s.quaternion);
    std::copy_n(dBodyGetLinearVel(b), 3, s.linear);
    std::copy_n(dBodyGetAngularVel(b), 3, s.angular);
    std::copy_n(dBodyGetForce(b), 3, s.force);
    std::copy_n(dBodyGetTorque(b), 3, s.torque);
    snapshots_.push_back(s);
  }
}

void OdeWorld::dantzig_step(double dt) {
  snapshots_.clear();
  snapshot_space(space_);  // a body with several geoms is saved more than once: harmless
  g_lcp_failed = false;
  g_previous_handler = dGetMessageHandler();
  dSetMessageHandler(&lcp_message_handler);
  dWorldStep(world_, dt);
  dSetMessageHandler(g_previous_handler);
  if (!g_lcp_failed) return;
  ++lcp_fallbacks_;
  for (const Snapshot& s : snapshots_) {
    dBodySetPosition(s.body, s.position[0], s.position[1], s.position[2]);
    dBodySetQuaternion(s.body, s.quaternion);
    dBodySetLinearVel(s.body, s.linear[0], s.linear[1], s.linear[2]);
    dBodySetAngularVel(s.body, s.angular[0], s.angular[1], s.angular[2]);
    dBodySetForce(s.body, s.force[0], s.force[1], s.force[2]);
    dBodySetTorque(s.body, s.torque[0], s.torque[1], s.torque[2]);
  }
  quick_step(world_, dt, solver_.quick_step_iterations);
}

}  // namespace fracture::ode
