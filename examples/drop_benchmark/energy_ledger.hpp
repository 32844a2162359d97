// Energy bookkeeping for a set of bodies in a World, to tell an engine that creates energy from
// one that does not. Without sources, the bodies' kinetic energy can be at most what they had at
// the start, plus the potential energy they lost since, plus what every fracture added when it
// swapped a body for its pieces (E_S - E_F by SPEC §7, measured here across the swap rather than
// taken from the event). The reference is never restarted: restarting it at each fracture (the
// earlier measure) made a few millijoules of jitter under a resting heavy body count as a ratio
// of 10.
#pragma once

#include <algorithm>
#include <set>

#include "fracture/world/world.hpp"

namespace drop {

struct Energy {
  double kinetic = 0;    ///< (J)
  double potential = 0;  ///< gravitational, zero at the world origin (J)
  double total() const { return kinetic + potential; }
};

// The kinetic and potential energy of the bodies of `ids` that exist in `world`.
inline Energy energy_of(const fracture::World& world, const std::set<fracture::BodyId>& ids) {
  const Eigen::Vector3d g = world.gravity();
  Energy e;
  for (const fracture::BodyId id : ids)
    if (auto s = world.body_state(id)) {
      e.kinetic += fracture::kinetic_energy(*s);
      e.potential -= s->mass * g.dot(s->position);
    }
  return e;
}

class EnergyLedger {
 public:
  /// Starts the account at `start`.
  void open(const Energy& start) {
    start_ = start;
    added_ = 0;
    lowest_net_ = start.total();
    created_ = most_allowed_ = 0;
    open_ = true;
  }
  bool is_open() const { return open_; }

  /// A fracture swapped bodies: the energy of the same set just before and just after the swap.
  void credit_swap(const Energy& before, const Energy& after) { added_ += after.total() - before.total(); }

  /// Records the energy at a step. Without sources, the mechanical energy less the fractures'
  /// additions can only fall; each rise above its lowest earlier value is energy the engine made,
  /// whatever was dissipated before (which the ratio cannot see).
  void observe(const Energy& now) {
    const double net = now.total() - added_;
    lowest_net_ = std::min(lowest_net_, net);
    created_ = std::max(created_, net - lowest_net_);
    most_allowed_ = std::max(most_allowed_, allowed_kinetic(now));
  }
  /// The largest rise of the mechanical energy less the fractures' additions above its lowest
  /// earlier value (J), over the observed steps.
  double energy_created() const { return created_; }
  /// The largest kinetic energy allowed at any observed step (J): the scale of the scene's energy.
  double most_allowed_kinetic() const { return most_allowed_; }

  /// The most kinetic energy the bodies may have now without an energy source (J).
  double allowed_kinetic(const Energy& now) const { return start_.kinetic + (start_.potential - now.potential) + added_; }

  /// Kinetic energy over the allowed one (<= 1 without a source); 0 while the allowance is below
  /// `floor` (J), where the ratio would measure round-off.
  double ratio(const Energy& now, double floor = 1e-3) const {
    const double allowed = allowed_kinetic(now);
    return allowed > floor ? now.kinetic / allowed : 0;
  }

 private:
  Energy start_;
  double added_ = 0;
  double lowest_net_ = 0, created_ = 0, most_allowed_ = 0;
  bool open_ = false;
};

}  // namespace drop
