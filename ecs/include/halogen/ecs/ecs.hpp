// Umbrella header of halogen_ecs for gameplay/ code that uses all of it.
#pragma once

#include "halogen/ecs/access.hpp"
#include "halogen/ecs/changed.hpp"
#include "halogen/ecs/command_buffer.hpp"
#include "halogen/ecs/entity.hpp"
#include "halogen/ecs/executor.hpp"
#include "halogen/ecs/frame_graph.hpp"
#include "halogen/ecs/group.hpp"
#include "halogen/ecs/registry.hpp"
#include "halogen/ecs/scheduler.hpp"
#include "halogen/ecs/serial_executor.hpp"
#include "halogen/ecs/system_context.hpp"
#include "halogen/ecs/view.hpp"
