// Umbrella header of halogen_ecs for gameplay/ code that uses all of it.
#pragma once

#include "halogen/ecs/access.h"
#include "halogen/ecs/changed.h"
#include "halogen/ecs/command_buffer.h"
#include "halogen/ecs/entity.h"
#include "halogen/ecs/executor.h"
#include "halogen/ecs/frame_graph.h"
#include "halogen/ecs/group.h"
#include "halogen/ecs/registry.h"
#include "halogen/ecs/scheduler.h"
#include "halogen/ecs/serial_executor.h"
#include "halogen/ecs/system_context.h"
#include "halogen/ecs/view.h"
