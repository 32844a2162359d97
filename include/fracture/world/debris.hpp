#pragma once
// The debris policy ("model no more than a scene needs"): which pieces enter the engine as full
// bodies, and when live debris leaves it. Events still report every piece and its mass; the
// policy only decides what the engine simulates. DebrisTable is FractureSystem's bookkeeping of
// the pieces it created: their age, size and sleep, and the order in which they go.

#include <algorithm>
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "fracture/world/world.hpp"

namespace fracture {

/// What becomes of pieces too small to be worth a full body.
enum class DustPolicy {
  Remove,    ///< not simulated: reported in the event (PieceBody::dust) with its mass and velocity
  BoxShape,  ///< simulated with an 8-vertex box (its principal bounding box) instead of its hull
};

/// FractureSystemSettings::debris. Sizes are bounding-box diagonals (m); times are simulated (s).
struct DebrisSettings {
  double dust_size = 0.02;  ///< (m) smaller pieces are dust
  DustPolicy dust = DustPolicy::Remove;
  /// (m) smaller pieces are small debris: they collide with everything but each other
  /// (RigidBodyDesc::small_debris); 0: off.
  double small_size = 0.05;
  /// (s) a piece at rest this long is removed; 0: never. At rest: asleep in the engine, or moving
  /// slower than rest_speed (its centre, and its rim by its angular velocity): an engine keeps a
  /// heap of debris awake while any piece of it jitters, so its own sleep comes late or never.
  double remove_after_sleep = 1.0;
  double rest_speed = 0.05;  ///< (m/s)
  double max_lifetime = 0;   ///< (s) a piece older than this is removed; 0: never

  /// No policy: every piece a full body that collides with all and stays (max_debris still holds).
  static DebrisSettings keep_all() {
    DebrisSettings s;
    s.dust_size = s.small_size = s.remove_after_sleep = s.max_lifetime = 0;
    return s;
  }
};

namespace detail {

/// The live pieces FractureSystem created. Deterministic: no clocks, only step counts.
class DebrisTable {
 public:
  struct Entry {
    long long born = 0;     // update() count at creation
    double size = 0;        // bounding-box diagonal (m)
    double asleep_for = 0;  // (s) of continuous rest
  };

  void add(BodyId id, long long step, double size) { entries_[id] = Entry{step, size, 0.0}; }
  void erase(BodyId id) { entries_.erase(id); }
  bool contains(BodyId id) const { return entries_.count(id) != 0; }
  int size() const { return static_cast<int>(entries_.size()); }

  /// Advances rest clocks by dt (s) from the world's states and returns, in id order, the pieces
  /// the policy removes now (at rest too long, or too old). Pieces gone from the world are forgotten.
  std::vector<BodyId> expire(const World& world, const DebrisSettings& policy, long long step, double dt) {
    std::vector<BodyId> out;
    for (auto it = entries_.begin(); it != entries_.end();) {
      const std::optional<BodyState> s = world.body_state(it->first);
      if (!s) {
        it = entries_.erase(it);
        continue;
      }
      Entry& e = it->second;
      const double v = policy.rest_speed;
      const bool resting = s->asleep || (s->linear_velocity.squaredNorm() < v * v && s->angular_velocity.norm() * 0.5 * e.size < v);
      e.asleep_for = resting ? e.asleep_for + dt : 0.0;
      const bool slept = policy.remove_after_sleep > 0 && e.asleep_for >= policy.remove_after_sleep;
      const bool old = policy.max_lifetime > 0 && static_cast<double>(step - e.born) * dt >= policy.max_lifetime;
      if (slept || old) out.push_back(it->first);
      ++it;
    }
    return out;
  }

  /// The `count` pieces to remove first to make room: the oldest, and among pieces of one age
  /// the smallest (ties by id). Pieces for which keep(id) is true are never chosen.
  template <class Keep>
  std::vector<BodyId> oldest_smallest(int count, Keep&& keep) const {
    std::vector<std::pair<BodyId, Entry>> order;
    for (const auto& e : entries_)
      if (!keep(e.first)) order.emplace_back(e.first, e.second);
    std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) {
      if (a.second.born != b.second.born) return a.second.born < b.second.born;
      if (a.second.size != b.second.size) return a.second.size < b.second.size;
      return a.first < b.first;
    });
    std::vector<BodyId> out;
    for (int i = 0; i < count && i < static_cast<int>(order.size()); ++i) out.push_back(order[static_cast<size_t>(i)].first);
    return out;
  }

 private:
  std::map<BodyId, Entry> entries_;
};

}  // namespace detail
}  // namespace fracture
