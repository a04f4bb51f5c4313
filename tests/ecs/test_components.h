// Component types and helpers shared by the ECS test suites.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>

#include "halogen/ecs/check.h"

namespace halogen::ecs::test {

struct Position {
  float x = 0, y = 0, z = 0;
};
struct Velocity {
  float x = 0, y = 0, z = 0;
};
struct Health {
  int value = 0;
};
struct A {
  int v = 0;
};
struct B {
  int v = 0;
};
struct C {
  int v = 0;
};

}  // namespace halogen::ecs::test

// Contract violations abort in debug builds and throw ecs::Error in release ones (check.h);
// tests assert whichever the build promises. Variadic: the expression may contain commas (template arguments).
#ifdef NDEBUG
#define EXPECT_ECS_CHECK_FAILS(...) EXPECT_THROW((__VA_ARGS__), ::halogen::ecs::Error)
#else
#define EXPECT_ECS_CHECK_FAILS(...) EXPECT_DEATH((__VA_ARGS__), "check failed")
#endif
