#pragma once
// The engines drop_benchmark can run: each gives a fracture::World with a static ground plane
// (z = 0, z up) and steps it.

#include <memory>
#include <string>
#include <vector>

#include "fracture/world/world.hpp"

namespace drop {

class EngineScene {
 public:
  virtual ~EngineScene() = default;
  virtual fracture::World& world() = 0;
  /// Advances the engine by dt seconds (one step).
  virtual void step(double dt) = 0;
};

/// "bullet" or "ode"; nullptr when that engine was not built in.
std::unique_ptr<EngineScene> make_scene(const std::string& engine, double ground_friction, double ground_restitution);

/// The engines built into this executable.
std::vector<std::string> available_engines();

}  // namespace drop
