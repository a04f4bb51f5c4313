// Gameplay events: what happened during a simulation tick (a shot hit something, the player
// used a switch, a script raised an event), for scripts' on_event hooks and other systems.
// Events raised during tick N are visible to everyone during tick N + 1, in the order they
// were raised, so the result does not depend on which system ran first.
#pragma once

#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "halogen/ecs/entity.h"

namespace halogen::gameplay {

struct Event {
  std::string name;                     // "hit", "use", or any name a script raises
  ecs::Entity entity = ecs::null_entity;  // what it concerns (the entity hit, the switch used)
  ecs::Entity source = ecs::null_entity;  // who caused it (the player, a script's entity)
  glm::vec3 position{0.0f};
  glm::vec3 normal{0.0f};
  double value = 0.0;
  std::string text;
};

class EventQueue {
 public:
  // Raised now, visible after the next advance().
  void raise(Event e) { pending_.push_back(std::move(e)); }
  // The events of the previous tick.
  std::span<const Event> current() const { return current_; }
  // Start of a tick: last tick's raised events become current.
  void advance() {
    current_.swap(pending_);
    pending_.clear();
  }

 private:
  std::vector<Event> current_;
  std::vector<Event> pending_;
};

}  // namespace halogen::gameplay
