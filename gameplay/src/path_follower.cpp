// See path_follower.h.
#include "halogen/gameplay/path_follower.h"

#include <glm/gtc/matrix_transform.hpp>

#include "halogen/ecs/system_context.h"
#include "halogen/gameplay/components.h"

namespace halogen::gameplay {
namespace {

float polyline_length(const PathFollower& f) {
  float total = 0.0f;
  for (std::size_t i = 1; i < f.points.size(); ++i) total += glm::length(f.points[i] - f.points[i - 1]);
  if (f.loop && f.points.size() > 2) total += glm::length(f.points.front() - f.points.back());
  return total;
}

template <class World>
void update(World& world, float dt) {
  world.template view<PathFollower, Transform>().each([&](ecs::Entity e, const PathFollower&, const Transform&) {
    PathFollower& f = world.template write<PathFollower>(e);
    if (f.points.size() < 2) return;
    f.distance += f.speed * dt;
    const float total = polyline_length(f);
    const float period = f.loop ? total : 2.0f * total;
    if (period > 0.0f) f.distance = std::fmod(f.distance, period);
    const glm::mat4 m = path_frame(f, f.distance) * f.local;
    world.template write<Transform>(e) = transform_from(m);
  });
}

}  // namespace

glm::mat4 path_frame(const PathFollower& f, float distance) {
  if (f.points.size() < 2) return glm::translate(glm::mat4(1.0f), f.points.empty() ? glm::vec3(0) : f.points[0]);
  // Segments in travel order (ping-pong: forward, then the same points backwards).
  std::vector<glm::vec3> route = f.points;
  if (f.loop && f.points.size() > 2) route.push_back(f.points.front());
  if (!f.loop) route.insert(route.end(), f.points.rbegin() + 1, f.points.rend());
  float d = std::max(distance, 0.0f);
  glm::vec3 a = route[0], b = route[1];
  for (std::size_t i = 1; i < route.size(); ++i) {
    a = route[i - 1];
    b = route[i];
    const float len = glm::length(b - a);
    if (d <= len || i + 1 == route.size()) break;
    d -= len;
  }
  const float len = std::max(glm::length(b - a), 1e-6f);
  const glm::vec3 p = a + (b - a) * std::min(d / len, 1.0f);
  glm::vec3 forward = b - a;
  forward.y = 0.0f;
  forward = glm::length(forward) > 1e-6f ? glm::normalize(forward) : glm::vec3(0, 0, -1);
  const glm::vec3 up(0, 1, 0);
  const glm::vec3 right = glm::normalize(glm::cross(forward, up));
  glm::mat4 m(1.0f);
  m[0] = glm::vec4(right, 0.0f);
  m[1] = glm::vec4(up, 0.0f);
  m[2] = glm::vec4(-forward, 0.0f);
  m[3] = glm::vec4(p, 1.0f);
  return m;
}

void update_path_followers(ecs::Registry& registry, float dt) { update(registry, dt); }

void add_path_follower_system(ecs::Scheduler& scheduler, float tick_seconds) {
  scheduler.add_system("path_followers", ecs::Access().write<PathFollower>().write<Transform>(),
                       [tick_seconds](ecs::SystemContext& ctx) { update(ctx, tick_seconds); });
}

}  // namespace halogen::gameplay
