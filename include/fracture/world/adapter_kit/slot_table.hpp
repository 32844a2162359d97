#pragma once
// SlotTable: the id scheme every adapter hands out (fracture::BodyId): a slot index plus a
// generation. A freed slot's generation moves on, so the ids of a removed body stay invalid
// forever even after its slot holds another body; freed slots are reused last-freed first, so a
// scene that creates and removes bodies in the same order gets the same ids in every engine.
// Part of the adapter kit (fracture/world/adapter_kit/): plain C++, no engine types.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "fracture/world/world.hpp"

namespace fracture::adapter_kit {

/// Live values of type T addressed by BodyId. Not thread-safe (adapters are single-threaded, see
/// world.hpp). References returned stay valid until the next insert (the slots may move).
template <class T>
class SlotTable {
 public:
  /// Stores `value` in the last freed slot, or a new one; returns its id.
  BodyId insert(T value) {
    std::uint32_t index;
    if (free_.empty()) {
      index = static_cast<std::uint32_t>(slots_.size());
      slots_.emplace_back();
    } else {
      index = free_.back();
      free_.pop_back();
    }
    slots_[index].value.emplace(std::move(value));
    ++live_;
    return id_of(index);
  }

  /// The value of a live id; nullptr for an invalid, stale or out-of-range one.
  T* find(BodyId id) {
    if (!id.valid() || id.index >= slots_.size()) return nullptr;
    Slot& s = slots_[id.index];
    return s.value && s.generation == id.generation ? &*s.value : nullptr;
  }
  const T* find(BodyId id) const { return const_cast<SlotTable*>(this)->find(id); }

  /// Destroys the value of a live id and frees its slot (ignores other ids). Returns whether it did.
  bool erase(BodyId id) {
    if (!find(id)) return false;
    Slot& s = slots_[id.index];
    s.value.reset();
    if (++s.generation == 0) s.generation = 1;  // generation 0 means invalid
    free_.push_back(id.index);
    --live_;
    return true;
  }

  /// The id of slot `index` as it is now (valid only while the slot is live).
  BodyId id_of(std::uint32_t index) const { return {index, slots_[index].generation}; }
  /// Whether slot `index` holds a value.
  bool live(std::uint32_t index) const { return index < slots_.size() && slots_[index].value.has_value(); }
  /// The value in live slot `index` (unchecked: see live()).
  T& at(std::uint32_t index) { return *slots_[index].value; }
  const T& at(std::uint32_t index) const { return *slots_[index].value; }

  /// Live values.
  std::size_t size() const { return live_; }
  /// Slots ever made (live or free): the bound of a loop over indices.
  std::uint32_t slot_count() const { return static_cast<std::uint32_t>(slots_.size()); }

  /// Room for `more` new slots without moving the existing ones; grows geometrically,
  /// so repeated small reservations do not reallocate every time.
  void reserve(std::size_t more) {
    const std::size_t needed = slots_.size() + more;
    if (slots_.capacity() < needed) slots_.reserve(std::max(needed, 2 * slots_.capacity()));
  }

 private:
  struct Slot {
    std::optional<T> value;
    std::uint32_t generation = 1;  // of the live value, or of the next one when free
  };
  std::vector<Slot> slots_;
  std::vector<std::uint32_t> free_;
  std::size_t live_ = 0;
};

}  // namespace fracture::adapter_kit
