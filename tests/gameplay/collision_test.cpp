// CollisionWorld: exact ray hits on known boxes, BVH answers equal to brute force, sweeps that
// never end overlapping, bad input answered "no hit", SceneAsset instances transformed, and the
// same input building the same tree.
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "halogen/gameplay/collision.h"
#include "halogen/render/procedural.h"

namespace halogen::gameplay {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

void expect_vec_near(const glm::vec3& a, const glm::vec3& b, float tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

// A box of half extents (1, 2, 3) centred at (10, 0, 0), user id 77.
CollisionWorld one_box() {
  CollisionWorld w;
  w.add_box({1.0f, 2.0f, 3.0f}, glm::translate(glm::mat4(1.0f), {10.0f, 0.0f, 0.0f}), 77);
  w.build();
  return w;
}

TEST(CollisionWorld, RayCastHitsEachFaceOfABoxAtTheExactDistanceAndNormal) {
  const CollisionWorld w = one_box();
  struct Case {
    glm::vec3 origin, dir;
    float distance;
    glm::vec3 normal;
  };
  const Case cases[] = {
      {{0.0f, 0.3f, -0.7f}, {1, 0, 0}, 9.0f, {-1, 0, 0}},      // -X face at x = 9
      {{20.0f, -1.2f, 2.1f}, {-1, 0, 0}, 9.0f, {1, 0, 0}},     // +X face at x = 11
      {{10.4f, -7.5f, 0.5f}, {0, 1, 0}, 5.5f, {0, -1, 0}},     // -Y face at y = -2
      {{9.2f, 4.25f, -2.5f}, {0, -1, 0}, 2.25f, {0, 1, 0}},    // +Y face at y = 2
      {{10.0f, 0.0f, -13.0f}, {0, 0, 1}, 10.0f, {0, 0, -1}},   // -Z face at z = -3
      {{10.9f, 1.9f, 4.0f}, {0, 0, -1}, 1.0f, {0, 0, 1}},      // +Z face at z = 3, near a corner
      {{10.0f, 0.0f, -13.0f}, {0, 0, 5}, 10.0f, {0, 0, -1}},   // direction need not be unit
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(testing::Message() << "origin " << c.origin.x << "," << c.origin.y << "," << c.origin.z);
    const auto hit = w.raycast(c.origin, c.dir);
    ASSERT_TRUE(hit.has_value());
    EXPECT_NEAR(hit->distance, c.distance, 1e-5f);
    expect_vec_near(hit->normal, c.normal, 1e-5f);
    expect_vec_near(hit->point, c.origin + glm::normalize(c.dir) * c.distance, 1e-5f);
    EXPECT_EQ(hit->user_id, 77u);
    EXPECT_EQ(hit->instance, 0u);
    EXPECT_LT(hit->triangle, 12u);
  }
  // A diagonal ray onto the -X face: distance = 9 / cos.
  const glm::vec3 dir = glm::normalize(glm::vec3(3.0f, 0.5f, 0.25f));
  const auto hit = w.raycast({0.0f, 0.0f, 0.0f}, dir);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->distance, 9.0f / dir.x, 1e-5f);
  expect_vec_near(hit->normal, {-1, 0, 0}, 1e-5f);
}

TEST(CollisionWorld, RayCastFromInsideHitsTheFarFaceFacingTheOrigin) {
  const CollisionWorld w = one_box();
  const auto hit = w.raycast({10.0f, 0.0f, 0.0f}, {0, 1, 0});
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->distance, 2.0f, 1e-5f);
  expect_vec_near(hit->normal, {0, -1, 0}, 1e-5f);
}

TEST(CollisionWorld, RotatedBoxFacesAreHitWhereTheTransformPutsThem) {
  CollisionWorld w;
  const glm::mat4 m = glm::rotate(glm::translate(glm::mat4(1.0f), {0.0f, 0.0f, -5.0f}), glm::radians(90.0f), {0, 1, 0});
  w.add_box({2.0f, 1.0f, 0.5f}, m);  // rotated: 0.5 along X, 2 along Z
  w.build();
  const auto hx = w.raycast({-4.0f, 0.0f, -5.0f}, {1, 0, 0});
  ASSERT_TRUE(hx.has_value());
  EXPECT_NEAR(hx->distance, 3.5f, 1e-5f);
  expect_vec_near(hx->normal, {-1, 0, 0}, 1e-5f);
  const auto hz = w.raycast({0.0f, 0.0f, 0.0f}, {0, 0, -1});
  ASSERT_TRUE(hz.has_value());
  EXPECT_NEAR(hz->distance, 3.0f, 1e-5f);
  expect_vec_near(hz->normal, {0, 0, 1}, 1e-5f);
  EXPECT_EQ(hz->user_id, kNoUserId);
}

TEST(CollisionWorld, RayCastRespectsMaxDistanceAndMisses) {
  const CollisionWorld w = one_box();
  EXPECT_FALSE(w.raycast({0, 0, 0}, {1, 0, 0}, 8.99f).has_value());
  EXPECT_TRUE(w.raycast({0, 0, 0}, {1, 0, 0}, 9.0f).has_value());  // exactly at the limit counts
  EXPECT_FALSE(w.raycast({0, 0, 0}, {-1, 0, 0}).has_value());
  EXPECT_FALSE(w.raycast({0, 5, 0}, {1, 0, 0}).has_value());
  EXPECT_FALSE(w.raycast({0, 2.5f, 0}, {1, 0, 0}).has_value());  // just above the top
}

TEST(CollisionWorld, AbsurdQueriesGiveNoHitAndNeverCrash) {
  const CollisionWorld w = one_box();
  const glm::vec3 bad_points[] = {{kNaN, 0, 0}, {0, kInf, 0}, {1e30f, 0, 0}, {0, 0, -3e38f}};
  for (const glm::vec3& p : bad_points) {
    EXPECT_FALSE(w.raycast(p, {1, 0, 0}).has_value());
    EXPECT_FALSE(w.overlap_sphere(p, 1.0f));
    EXPECT_FALSE(w.overlap_capsule({p, {10, 0, 0}, 0.5f}));
    EXPECT_FALSE(w.sweep_capsule({p, p, 0.5f}, {1, 0, 0}).has_value());
    EXPECT_FALSE(w.sweep_capsule({{0, 0, 0}, {0, 1, 0}, 0.5f}, p).has_value());
    EXPECT_FALSE(w.raycast({0, 0, 0}, p).has_value());
  }
  EXPECT_FALSE(w.raycast({0, 0, 0}, {0, 0, 0}).has_value());
  EXPECT_FALSE(w.raycast({0, 0, 0}, {1e-30f, 0, 0}).has_value());
  EXPECT_FALSE(w.raycast({0, 0, 0}, {1, 0, 0}, kNaN).has_value());
  EXPECT_FALSE(w.raycast({0, 0, 0}, {1, 0, 0}, -1.0f).has_value());
  EXPECT_TRUE(w.raycast({0, 0, 0}, {1, 0, 0}, kInf).has_value());  // unlimited is fine
  EXPECT_FALSE(w.overlap_sphere({10, 0, 0}, kNaN));
  EXPECT_FALSE(w.overlap_sphere({10, 0, 0}, -1.0f));
  EXPECT_FALSE(w.sweep_capsule({{0, 0, 0}, {0, 0, 0}, 0.5f}, {0, 0, 0}).has_value());  // zero motion
  EXPECT_FALSE(w.sweep_capsule({{0, 0, 0}, {0, 0, 0}, kNaN}, {1, 0, 0}).has_value());
  EXPECT_FALSE(w.sweep_capsule({{0, 0, 0}, {0, 0, 0}, 0.5f}, {1e30f, 0, 0}).has_value());
  std::vector<Contact> contacts;
  EXPECT_EQ(w.capsule_contacts({{10, 0, 0}, {10, 0, 0}, 0.5f}, kNaN, contacts), 0u);
  // An empty world answers everything with "nothing".
  CollisionWorld empty;
  EXPECT_FALSE(empty.raycast({0, 0, 0}, {1, 0, 0}).has_value());
  EXPECT_FALSE(empty.overlap_sphere({0, 0, 0}, 1.0f));
  EXPECT_FALSE(empty.sweep_capsule({{0, 0, 0}, {0, 1, 0}, 0.3f}, {1, 0, 0}).has_value());
}

TEST(CollisionWorld, DegenerateAndInvalidTrianglesAreSkippedAndCounted) {
  CollisionWorld w;
  const glm::vec3 p[] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}, {kNaN, 0, 0}, {1, 0, 0}, {0, 0, 1e9f}};
  const uint32_t idx[] = {
      0, 1, 2,   // good
      0, 1, 3,   // collinear: zero area
      1, 5, 2,   // two equal vertices
      0, 0, 0,   // a point
      0, 4, 2,   // NaN vertex
      0, 1, 99,  // index out of range
      0, 1, 6,   // beyond kMaxCoordinate
      2, 1,      // trailing indices: ignored
  };
  w.add_triangles(p, idx, glm::mat4(1.0f), 5);
  w.build();
  EXPECT_EQ(w.triangle_count(), 1u);
  EXPECT_EQ(w.stats().skipped_degenerate, 3u);
  EXPECT_EQ(w.stats().skipped_invalid, 3u);
  const auto hit = w.raycast({0.2f, 0.2f, 1.0f}, {0, 0, -1});
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->triangle, 0u);
  EXPECT_EQ(hit->user_id, 5u);
  EXPECT_NEAR(hit->distance, 1.0f, 1e-6f);
  EXPECT_THROW((void)w.triangle_vertices(1), std::out_of_range);
}

TEST(CollisionWorld, BrokenSceneAssetPrimitivesAreSkippedNotRead) {
  render::SceneAsset scene;
  const uint32_t mat = render::add_material(scene, {});
  const uint32_t box = render::add_box(scene, {0.5f, 0.5f, 0.5f}, glm::mat4(1.0f), mat);
  render::PrimitiveAsset past_end = scene.meshes[box].primitives[0];
  past_end.first_index = static_cast<uint32_t>(scene.indices.size()) - 3;  // runs past the index array
  render::PrimitiveAsset bad_offset = scene.meshes[box].primitives[0];
  bad_offset.vertex_offset = -100000;  // every vertex index negative
  scene.meshes.push_back({"broken", {past_end, bad_offset}});
  CollisionWorld w;
  w.add_mesh(scene, 1, glm::mat4(1.0f), 3);
  w.add_mesh(scene, 99, glm::mat4(1.0f), 4);  // no such mesh: an empty instance
  w.add_scene_instance(scene, 99, 5);         // no such instance: an empty instance
  w.add_mesh(scene, box, glm::mat4(1.0f), 6);
  w.build();
  EXPECT_EQ(w.instances(), 4u);
  EXPECT_EQ(w.triangle_count(), 12u);
  EXPECT_EQ(w.stats().skipped_invalid, 12u + 12u);
  const auto hit = w.raycast({0, 0, 5}, {0, 0, -1});
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->user_id, 6u);
}

TEST(CollisionWorld, QueryAfterAddingGeometryWithoutRebuildIsACheckedError) {
  CollisionWorld w = one_box();
  w.add_box({1, 1, 1}, glm::mat4(1.0f));
  EXPECT_FALSE(w.built());
  EXPECT_THROW((void)w.raycast({0, 0, 0}, {1, 0, 0}), std::logic_error);
  EXPECT_THROW((void)w.overlap_sphere({0, 0, 0}, 1.0f), std::logic_error);
  w.build();
  const auto hit = w.raycast({0, 0, -5}, {0, 0, 1});
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->instance, 1u);
  EXPECT_NEAR(hit->distance, 4.0f, 1e-5f);
}

TEST(CollisionWorld, SceneAssetInstancesAreTransformedAndCarryTheirUserIds) {
  render::SceneAsset scene;
  const uint32_t mat = render::add_material(scene, {});
  const uint32_t box = render::add_box(scene, {0.5f, 0.5f, 0.5f}, glm::translate(glm::mat4(1.0f), {0, 0, -4}), mat);
  scene.instances.push_back({box, glm::translate(glm::mat4(1.0f), {3, 0, 0}) *
                                      glm::scale(glm::mat4(1.0f), {2, 2, 2})});
  render::add_plane(scene, 10.0f, glm::translate(glm::mat4(1.0f), {0, -1, 0}), mat);
  CollisionWorld w;
  EXPECT_EQ(w.add_scene(scene, 9), 0u);
  EXPECT_EQ(w.add_mesh(scene, box, glm::translate(glm::mat4(1.0f), {0, 0, 6}), 1234), 3u);
  w.build();
  EXPECT_EQ(w.instances(), 4u);
  EXPECT_EQ(w.triangle_count(), 12u * 3 + 2);
  auto hit = w.raycast({0, 0, 0}, {0, 0, -1});
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->distance, 3.5f, 1e-5f);
  EXPECT_EQ(hit->instance, 0u);
  EXPECT_EQ(hit->user_id, 9u);
  hit = w.raycast({0, 0, 0}, {1, 0, 0});  // the scaled instance: x in [2, 4]
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->distance, 2.0f, 1e-5f);
  EXPECT_EQ(hit->instance, 1u);
  hit = w.raycast({0, 5, 0.2f}, {0, -1, 0});  // the floor plane at y = -1
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->distance, 6.0f, 1e-5f);
  expect_vec_near(hit->normal, {0, 1, 0}, 1e-6f);
  EXPECT_EQ(hit->instance, 2u);
  hit = w.raycast({0, 0, 0}, {0, 0, 1});
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->distance, 5.5f, 1e-5f);
  EXPECT_EQ(hit->user_id, 1234u);
}

// A cluttered level: random triangles of all sizes and orientations plus boxes.
CollisionWorld random_world(uint32_t seed, int triangles, int boxes) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> pos(-20.0f, 20.0f), size(0.05f, 3.0f), unit(-1.0f, 1.0f);
  CollisionWorld w;
  std::vector<glm::vec3> p;
  std::vector<uint32_t> idx;
  for (int i = 0; i < triangles; ++i) {
    const glm::vec3 c(pos(rng), pos(rng) * 0.3f, pos(rng));
    const float s = size(rng);
    for (int k = 0; k < 3; ++k) {
      idx.push_back(static_cast<uint32_t>(p.size()));
      p.push_back(c + glm::vec3(unit(rng), unit(rng), unit(rng)) * s);
    }
  }
  w.add_triangles(p, idx, glm::mat4(1.0f), 1);
  for (int i = 0; i < boxes; ++i) {
    const glm::mat4 m = glm::rotate(glm::translate(glm::mat4(1.0f), {pos(rng), pos(rng) * 0.3f, pos(rng)}),
                                    unit(rng) * 3.0f, glm::normalize(glm::vec3(unit(rng), 1.0f, unit(rng))));
    w.add_box({size(rng), size(rng), size(rng)}, m, 100 + static_cast<uint64_t>(i));
  }
  w.build();
  return w;
}

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(CollisionWorld, BvhRayCastsEqualBruteForceOnThousandsOfRandomRays) {
  const CollisionWorld w = random_world(7, 3000, 200);
  ASSERT_GT(w.stats().bvh_nodes, 100u);
  ASSERT_LE(w.stats().bvh_max_leaf, CollisionWorld::kLeafSize);
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> pos(-30.0f, 30.0f), unit(-1.0f, 1.0f), range(0.5f, 80.0f);
  int hits = 0;
  for (int i = 0; i < 5000; ++i) {
    const glm::vec3 o(pos(rng), pos(rng) * 0.4f, pos(rng));
    glm::vec3 d(unit(rng), unit(rng), unit(rng));
    if (i % 10 == 0) d = glm::vec3(0, 0, 0), d[i % 3] = 1.0f;  // axis-aligned rays too
    const float max_d = i % 3 == 0 ? range(rng) : kMaxCoordinate;
    const auto fast = w.raycast(o, d, max_d);
    const auto slow = w.raycast_brute_force(o, d, max_d);
    ASSERT_EQ(fast.has_value(), slow.has_value()) << "ray " << i;
    if (!fast) continue;
    ++hits;
    ASSERT_EQ(fast->triangle, slow->triangle) << "ray " << i;
    ASSERT_TRUE(same_bits(fast->distance, slow->distance)) << "ray " << i;
    EXPECT_EQ(fast->instance, slow->instance);
    EXPECT_EQ(fast->user_id, slow->user_id);
  }
  EXPECT_GT(hits, 1500);  // the test means something
  EXPECT_LT(hits, 5000);
}

TEST(CollisionWorld, SameInputBuildsTheSameTreeAndAnswers) {
  const CollisionWorld a = random_world(3, 2000, 50);
  const CollisionWorld b = random_world(3, 2000, 50);
  const CollisionWorld c = random_world(4, 2000, 50);
  EXPECT_EQ(a.bvh_hash(), b.bvh_hash());
  EXPECT_NE(a.bvh_hash(), c.bvh_hash());
  EXPECT_LE(a.stats().bvh_depth, 80u);
}

TEST(CollisionWorld, SphereAndCapsuleOverlapAtKnownDistances) {
  const CollisionWorld w = one_box();  // x in [9, 11], y in [-2, 2], z in [-3, 3]
  EXPECT_FALSE(w.overlap_sphere({8.0f, 0.0f, 0.0f}, 0.99f));
  EXPECT_TRUE(w.overlap_sphere({8.0f, 0.0f, 0.0f}, 1.01f));
  // The world is surfaces, not solids: deep inside the box, no face is near.
  EXPECT_FALSE(w.overlap_sphere({10.0f, 0.0f, 0.0f}, 0.1f));
  // Corner (9, 2, 3): distance from (8, 3, 4) is sqrt(3).
  EXPECT_FALSE(w.overlap_sphere({8.0f, 3.0f, 4.0f}, 1.73f));
  EXPECT_TRUE(w.overlap_sphere({8.0f, 3.0f, 4.0f}, 1.74f));
  // A vertical capsule beside the -X face, 0.3 away, and one whose cap dips onto the top.
  EXPECT_FALSE(w.overlap_capsule({{8.7f, -5.0f, 0.0f}, {8.7f, 5.0f, 0.0f}, 0.29f}));
  EXPECT_TRUE(w.overlap_capsule({{8.7f, -5.0f, 0.0f}, {8.7f, 5.0f, 0.0f}, 0.31f}));
  EXPECT_TRUE(w.overlap_capsule({{10.0f, 2.3f, 0.0f}, {10.0f, 4.0f, 0.0f}, 0.35f}));
  EXPECT_FALSE(w.overlap_capsule({{10.0f, 2.4f, 0.0f}, {10.0f, 4.0f, 0.0f}, 0.35f}));
  // Crossing the box's faces through its interior.
  EXPECT_TRUE(w.overlap_capsule({{5.0f, 0.0f, 0.0f}, {15.0f, 0.0f, 0.0f}, 0.01f}));
}

TEST(CollisionWorld, ContactsGiveDepthAndOutwardNormals) {
  const CollisionWorld w = one_box();
  std::vector<Contact> contacts;
  ASSERT_GT(w.capsule_contacts({{8.8f, 0.0f, 0.0f}, {8.8f, 1.0f, 0.0f}, 0.3f}, 0.0f, contacts), 0u);
  for (const Contact& c : contacts) {
    expect_vec_near(c.normal, {-1, 0, 0}, 1e-5f);
    EXPECT_NEAR(c.depth, 0.1f, 1e-5f);
    EXPECT_EQ(c.user_id, 77u);
  }
  for (std::size_t i = 1; i < contacts.size(); ++i) EXPECT_LT(contacts[i - 1].triangle, contacts[i].triangle);
  EXPECT_EQ(w.capsule_contacts({{8.5f, 0.0f, 0.0f}, {8.5f, 1.0f, 0.0f}, 0.3f}, 0.25f, contacts), contacts.size());
  ASSERT_FALSE(contacts.empty());
  EXPECT_NEAR(contacts[0].depth, -0.2f, 1e-5f);
  EXPECT_EQ(w.capsule_contacts({{8.5f, 0.0f, 0.0f}, {8.5f, 1.0f, 0.0f}, 0.3f}, 0.19f, contacts), 0u);
}

TEST(CollisionWorld, CapsuleSweepStopsAtTheFaceWithTheFaceNormal) {
  const CollisionWorld w = one_box();
  const Capsule c{{5.0f, -0.5f, 0.2f}, {5.0f, 0.5f, 0.2f}, 0.35f};
  const auto hit = w.sweep_capsule(c, {10.0f, 0.0f, 0.0f});
  ASSERT_TRUE(hit.has_value());
  const float expected = 9.0f - 0.35f - 5.0f;  // 3.65 m
  EXPECT_LE(hit->distance, expected + 1e-6f);
  EXPECT_GE(hit->distance, expected - 2e-5f);
  EXPECT_NEAR(hit->time, expected / 10.0f, 2e-6f);
  expect_vec_near(hit->normal, {-1, 0, 0}, 1e-5f);
  EXPECT_NEAR(hit->point.x, 9.0f, 1e-5f);
  EXPECT_FALSE(hit->started_overlapping);
  EXPECT_EQ(hit->user_id, 77u);
  // Falling onto the top: the lower cap meets y = 2.
  const auto down = w.sweep_capsule({{10.0f, 5.0f, 0.0f}, {10.0f, 6.0f, 0.0f}, 0.35f}, {0.0f, -10.0f, 0.0f});
  ASSERT_TRUE(down.has_value());
  EXPECT_NEAR(down->distance, 5.0f - 2.0f - 0.35f, 2e-5f);
  expect_vec_near(down->normal, {0, 1, 0}, 1e-5f);
  // Moving away or past: nothing.
  EXPECT_FALSE(w.sweep_capsule(c, {-10.0f, 0.0f, 0.0f}).has_value());
  EXPECT_FALSE(w.sweep_capsule(c, {0.0f, 0.0f, 10.0f}).has_value());
  EXPECT_FALSE(w.sweep_capsule(c, {3.6f, 0.0f, 0.0f}).has_value());  // stops short of it
}

TEST(CollisionWorld, SphereSweepOntoAnEdgeGivesTheDiagonalNormal) {
  const CollisionWorld w = one_box();
  // A sphere moving along -Y past the edge x = 9, y = 2, offset so it meets the edge at 45 degrees.
  const float r = 0.5f, off = r * std::sqrt(0.5f);
  const auto hit = w.sweep_capsule({{9.0f - off, 5.0f, 0.0f}, {9.0f - off, 5.0f, 0.0f}, r}, {0.0f, -5.0f, 0.0f});
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->distance, 3.0f - off, 2e-5f);
  expect_vec_near(hit->normal, glm::normalize(glm::vec3(-1, 1, 0)), 1e-4f);
  expect_vec_near(hit->point, {9.0f, 2.0f, 0.0f}, 1e-4f);
}

TEST(CollisionWorld, SweepThroughAThinWallAtAnySpeedIsStoppedAtTheWall) {
  CollisionWorld w;
  w.add_box({0.025f, 3.0f, 3.0f}, glm::translate(glm::mat4(1.0f), {0.0f, 0.0f, 0.0f}));  // 5 cm thick
  w.build();
  for (float length : {1.0f, 50.0f, 200.0f, 5000.0f}) {
    const Capsule c{{-0.5f, -0.5f, 0.0f}, {-0.5f, 0.5f, 0.0f}, 0.35f};
    const auto hit = w.sweep_capsule(c, {length, 0.0f, 0.0f});
    ASSERT_TRUE(hit.has_value()) << length;
    EXPECT_NEAR(hit->distance, 0.5f - 0.025f - 0.35f, 2e-5f);
    // An infinitely thin capsule too.
    const auto ray_like = w.sweep_capsule({{-0.5f, 0, 0}, {-0.5f, 0, 0}, 0.0f}, {length, 0.0f, 0.0f});
    ASSERT_TRUE(ray_like.has_value()) << length;
  }
}

TEST(CollisionWorld, SweepOutOfAnOverlapIsFreeAndFurtherInStopsAtOnce) {
  const CollisionWorld w = one_box();
  const Capsule c{{8.8f, 0.0f, 0.0f}, {8.8f, 1.0f, 0.0f}, 0.3f};  // 0.1 into the -X face
  ASSERT_TRUE(w.overlap_capsule(c));
  EXPECT_FALSE(w.sweep_capsule(c, {-1.0f, 0.0f, 0.0f}).has_value());
  const auto in = w.sweep_capsule(c, {1.0f, 0.0f, 0.0f});
  ASSERT_TRUE(in.has_value());
  EXPECT_TRUE(in->started_overlapping);
  EXPECT_EQ(in->time, 0.0f);
}

TEST(CollisionWorld, CapsuleSweepsNeverEndOverlappingAndEqualBruteForce) {
  const CollisionWorld w = random_world(21, 1500, 150);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> pos(-22.0f, 22.0f), unit(-1.0f, 1.0f), radius(0.0f, 0.6f), len(0.0f, 40.0f);
  int tested = 0, hits = 0;
  for (int i = 0; i < 3000; ++i) {
    const glm::vec3 a(pos(rng), pos(rng) * 0.3f, pos(rng));
    const glm::vec3 b = a + glm::vec3(unit(rng), unit(rng), unit(rng)) * (i % 4 == 0 ? 0.0f : 1.2f);
    const Capsule c{a, b, radius(rng)};
    const glm::vec3 motion = glm::vec3(unit(rng), unit(rng) * 0.5f, unit(rng)) * len(rng);
    if (w.overlap_capsule(c)) continue;
    ++tested;
    const auto hit = w.sweep_capsule(c, motion);
    const auto ref = w.sweep_capsule_brute_force(c, motion);
    ASSERT_EQ(hit.has_value(), ref.has_value()) << i;
    const glm::vec3 reached = hit ? motion * hit->time : motion;
    ASSERT_FALSE(w.overlap_capsule({c.a + reached, c.b + reached, c.radius})) << "sweep " << i << " ends inside";
    if (!hit) continue;
    ++hits;
    ASSERT_TRUE(same_bits(hit->time, ref->time)) << i;
    EXPECT_EQ(hit->triangle, ref->triangle) << i;
    EXPECT_FALSE(hit->started_overlapping);
    EXPECT_NEAR(glm::length(hit->normal), 1.0f, 1e-5f);
    EXPECT_LE(glm::dot(hit->normal, motion), 1e-3f * glm::length(motion)) << "the normal opposes the motion";
    // And the contact is real: slightly further along, the capsule overlaps.
    const glm::vec3 beyond = reached + motion * (1e-4f / glm::length(motion) + 1e-6f);
    if (hit->time < 0.999f) {
      EXPECT_TRUE(w.overlap_capsule({c.a + beyond, c.b + beyond, c.radius + 1e-4f})) << i;
    }
  }
  EXPECT_GT(tested, 1000);
  EXPECT_GT(hits, 300);
}

}  // namespace
}  // namespace halogen::gameplay
