// See components.h.
#include "halogen/gameplay/components.h"

#include <cmath>

#define GLM_ENABLE_EXPERIMENTAL
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtx/matrix_decompose.hpp>

namespace halogen::gameplay {

glm::dmat4 to_matrix(const Transform& t) {
  // mat4_cast assumes a unit quaternion: q = s u (u of unit length) gives (1 - s^2) I + s^2 R(u),
  // a blend of no rotation and the rotation that squashes or stretches the object
  // (docs/STABILITY.md, "Degenerate geometry"), so it is normalised first; a zero or non-finite
  // one is no rotation.
  glm::dquat q(t.rotation);
  const double length = std::sqrt(glm::dot(q, q));
  q = std::isfinite(length) && length > 1e-12 ? q / length : glm::dquat(1.0, 0.0, 0.0, 0.0);
  glm::dmat4 m = glm::mat4_cast(q);
  m[0] *= double(t.scale.x);
  m[1] *= double(t.scale.y);
  m[2] *= double(t.scale.z);
  m[3] = glm::dvec4(t.position, 1.0);
  return m;
}

Transform transform_from(const glm::dmat4& m) {
  Transform t;
  glm::dvec3 position(m[3]), skew(0.0);
  glm::dvec4 perspective(0.0);
  glm::dvec3 scale(1.0);
  glm::dquat rotation(1.0, 0.0, 0.0, 0.0);
  if (!glm::decompose(m, scale, rotation, position, skew, perspective)) {  // not affine: keep the place
    scale = glm::dvec3(glm::length(glm::dvec3(m[0])), glm::length(glm::dvec3(m[1])), glm::length(glm::dvec3(m[2])));
    rotation = glm::dquat(1.0, 0.0, 0.0, 0.0);
  }
  t.position = position;
  t.rotation = glm::quat(rotation);
  t.scale = glm::vec3(scale);
  return t;
}

Transform transform_from(const glm::mat4& m) { return transform_from(glm::dmat4(m)); }

}  // namespace halogen::gameplay
