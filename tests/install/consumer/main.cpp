// Uses the installed headers (and, when installed, the engine adapters): builds a unit tet mesh
// and checks its volume; drops a box in each installed engine and checks it fell.
#include <fracture/fracture.hpp>

#include <cmath>
#include <cstdio>

#ifdef CONSUMER_HAS_BULLET
#include <fracture/bullet/bullet_world.hpp>
#endif
#ifdef CONSUMER_HAS_ODE
#include <fracture/ode/ode_world.hpp>
#endif

namespace {

// A 1 kg, 0.2 m cube released at 1 m for 0.2 s: it must be at 1 - g t^2 / 2.
template <class Adapter>
bool box_falls(const char* name) {
  auto world = Adapter::make_default(Eigen::Vector3d(0, 0, -9.81));
  fracture::RigidBodyDesc box;
  box.parts.resize(1);
  for (int i = 0; i < 8; ++i) box.parts[0].push_back(Eigen::Vector3d(i & 1 ? 0.1 : -0.1, i & 2 ? 0.1 : -0.1, i & 4 ? 0.1 : -0.1));
  box.mass = 1;
  box.principal_inertia = Eigen::Vector3d::Constant(1.0 / 6 * 0.04);
  box.position = Eigen::Vector3d(0, 0, 1);
  const fracture::BodyId id = world->create_body(box);
  for (int k = 0; k < 12; ++k) world->step(1.0 / 60);
  const double z = id.valid() ? world->body_state(id)->position.z() : 0;
  const bool ok = std::abs(z - (1 - 0.5 * 9.81 * 0.2 * 0.2)) < 0.02;
  std::printf("consumer: %s box at z = %.4f m, %s\n", name, z, ok ? "ok" : "WRONG");
  return ok;
}

}  // namespace

int main() {
  fracture::TetMesh<double> mesh;
  mesh.nodes.resize(4, 3);
  mesh.nodes << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  mesh.tets.resize(1, 4);
  mesh.tets << 0, 1, 2, 3;
  mesh.update_topology();
  const auto quality = fracture::tet_quality(mesh);
  bool ok = std::abs(quality.volume - 1.0 / 6.0) < 1e-15 && mesh.boundary_faces.rows() == 4;
  std::printf("consumer: fracture %s, volume %.17g, %s\n", FRACTURE_VERSION_STRING, quality.volume, ok ? "ok" : "WRONG");
#ifdef CONSUMER_HAS_BULLET
  ok = box_falls<fracture::bullet::BulletWorld>("bullet") && ok;
#endif
#ifdef CONSUMER_HAS_ODE
  ok = box_falls<fracture::ode::OdeWorld>("ode") && ok;
#endif
  return ok ? 0 : 1;
}
