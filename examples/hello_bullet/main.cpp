// hello_bullet: your own Bullet world, made breakable. A glass cow falls 3 m and breaks.
#include <btBulletDynamicsCommon.h>

#include <cstdio>
#include <fracture/bullet/bullet_world.hpp>
#include <fracture/mesh/io_obj.hpp>
#include <fracture/mesh/tetrahedralize.hpp>
#include <fracture/world/fracture_system.hpp>

int main(int argc, char** argv) {
  // A plain Bullet world with a static ground plane (z up): yours, as it already is.
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld dynamics(&dispatcher, &broadphase, &solver, &config);
  dynamics.setGravity(btVector3(0, 0, -9.81));
  btStaticPlaneShape plane(btVector3(0, 0, 1), 0);
  btRigidBody ground(0, nullptr, &plane);
  dynamics.addRigidBody(&ground);

  // Breakable: the adapter, the system (meshing surfaces with OpenVDB), one glass body.
  fracture::bullet::BulletWorld world(dynamics);
  fracture::FractureSystemSettings settings;
  settings.mesher = fracture::tetrahedralize_to;
  fracture::FractureSystem system(world, settings);
  fracture::BreakableDesc cow;
  auto surface = fracture::read_obj(argc > 1 ? argv[1] : FRACTURE_ASSETS_DIR "/spot.obj");
  if (!surface) return std::printf("%s\n", surface.error().message.c_str()), 2;
  cow.surface = surface.value();
  cow.material = fracture::materials::glass();
  cow.position = {0, 0, 3.8};
  cow.orientation = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX());  // the OBJ is y up
  if (auto added = system.add_body(cow); !added) return std::printf("%s\n", added.error().message.c_str()), 2;

  for (int step = 0; step < 120; ++step) {
    dynamics.stepSimulation(1.0 / 60, 0);  // one 60 Hz step
    for (const fracture::FractureEvent& e : system.update().events)
      std::printf("t = %.3f s: broke into %zu pieces (strain energy %.1f J, %.1f ms)\n", step / 60.0, e.pieces.size(), e.strain_energy, e.ms.total);
  }
  dynamics.removeRigidBody(&ground);
}
