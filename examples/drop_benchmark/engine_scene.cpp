#include "engine_scene.hpp"

#ifdef DROP_HAS_BULLET
#include "fracture/bullet/bullet_world.hpp"
#endif
#ifdef DROP_HAS_ODE
#include "fracture/ode/ode_world.hpp"
#endif

namespace drop {
namespace {

// Both adapters offer the same example helpers: make_default, add_ground_plane, step.
template <class Adapter>
class AdapterScene final : public EngineScene {
 public:
  AdapterScene(double friction, double restitution) : adapter_(Adapter::make_default(Eigen::Vector3d(0, 0, -9.81))) {
    adapter_->add_ground_plane(Eigen::Vector3d(0, 0, 1), 0.0, friction, restitution);
  }
  fracture::World& world() override { return *adapter_; }
  void step(double dt) override { adapter_->step(dt); }

 private:
  std::unique_ptr<Adapter> adapter_;
};

}  // namespace

std::unique_ptr<EngineScene> make_scene(const std::string& engine, double friction, double restitution) {
#ifdef DROP_HAS_BULLET
  if (engine == "bullet") return std::make_unique<AdapterScene<fracture::bullet::BulletWorld>>(friction, restitution);
#endif
#ifdef DROP_HAS_ODE
  if (engine == "ode") return std::make_unique<AdapterScene<fracture::ode::OdeWorld>>(friction, restitution);
#endif
  (void)engine;
  (void)friction;
  (void)restitution;
  return nullptr;
}

std::vector<std::string> available_engines() {
  std::vector<std::string> names;
#ifdef DROP_HAS_BULLET
  names.push_back("bullet");
#endif
#ifdef DROP_HAS_ODE
  names.push_back("ode");
#endif
  return names;
}

}  // namespace drop
