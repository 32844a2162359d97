#include "engine_scene.hpp"

#ifdef DROP_HAS_BULLET
#include "fracture/bullet/bullet_world.hpp"
#endif
#ifdef DROP_HAS_ODE
#include "fracture/ode/ode_world.hpp"
#endif

namespace drop {
namespace {

// Every adapter offers the same example helpers: make_default, add_ground_plane, step
// (docs/engine_contract.md).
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

struct Engine {
  const char* name;  // drop_benchmark --engine, and the conformance suite's label
  std::unique_ptr<EngineScene> (*make)(double friction, double restitution);
};

template <class Adapter>
std::unique_ptr<EngineScene> make_adapter_scene(double friction, double restitution) {
  return std::make_unique<AdapterScene<Adapter>>(friction, restitution);
}

// The engines built in, in the order the conformance suite runs them. A new engine is one entry
// here (and its header above); its CMake target defines DROP_HAS_<ENGINE> (examples/CMakeLists.txt).
const std::vector<Engine>& engines() {
  static const std::vector<Engine> table = {
#ifdef DROP_HAS_BULLET
      {"bullet", &make_adapter_scene<fracture::bullet::BulletWorld>},
#endif
#ifdef DROP_HAS_ODE
      {"ode", &make_adapter_scene<fracture::ode::OdeWorld>},
#endif
  };
  return table;
}

}  // namespace

std::unique_ptr<EngineScene> make_scene(const std::string& engine, double friction, double restitution) {
  for (const Engine& e : engines())
    if (engine == e.name) return e.make(friction, restitution);
  return nullptr;
}

std::vector<std::string> available_engines() {
  std::vector<std::string> names;
  for (const Engine& e : engines()) names.push_back(e.name);
  return names;
}

}  // namespace drop
