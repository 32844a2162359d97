// hello_ode: your own ODE world and near callback, made breakable. A glass cow falls 3 m and breaks.
#include <ode/ode.h>

#include <cstdio>
#include <fracture/mesh/io_obj.hpp>
#include <fracture/mesh/tetrahedralize.hpp>
#include <fracture/ode/ode_world.hpp>
#include <fracture/world/fracture_system.hpp>

// Your near callback: the adapter makes the contact joints (with feedback) for each pair.
static void near_callback(void* data, dGeomID a, dGeomID b) { static_cast<fracture::ode::OdeWorld*>(data)->collide(a, b); }

int main(int argc, char** argv) {
  // A plain ODE world with a static ground plane (z up): yours, as it already is.
  dInitODE2(0);
  dWorldID dynamics = dWorldCreate();
  dWorldSetGravity(dynamics, 0, 0, -9.81);
  dWorldSetQuickStepNumIterations(dynamics, 50);
  dSpaceID space = dHashSpaceCreate(nullptr);
  dCreatePlane(space, 0, 0, 1, 0);

  // Breakable: the adapter, the system (meshing surfaces with OpenVDB), one glass body.
  {
    fracture::ode::OdeWorld world(dynamics, space);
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

    for (int step = 0; step < 120; ++step) {  // your step, 60 Hz: collide, solve, then after_step
      dSpaceCollide(space, &world, near_callback);
      dWorldQuickStep(dynamics, 1.0 / 60);  // dWorldStep is cubic in the contacts: seconds per step once the pieces land
      world.after_step(1.0 / 60);           // reads the joints' feedback before they are destroyed
      dJointGroupEmpty(world.contact_group());
      for (const fracture::FractureEvent& e : system.update().events)
        std::printf("t = %.3f s: broke into %zu pieces (strain energy %.1f J, %.1f ms)\n", step / 60.0, e.pieces.size(), e.strain_energy, e.ms.total);
    }
  }  // the adapter and the system go before the world they refer to
  dSpaceDestroy(space);
  dWorldDestroy(dynamics);
  dCloseODE();
}
