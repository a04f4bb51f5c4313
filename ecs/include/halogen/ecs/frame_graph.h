// FrameGraph: the job graph the Scheduler derives from system declarations. Pure data, built
// deterministically from registration order alone, so two runs (or two machines) compare equal;
// tests and the debug overlay print it with describe().
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "halogen/ecs/access.h"

namespace halogen::ecs {

struct FrameGraphNode {
  std::string name;
  std::uint32_t stage = 0;                   // sync points split a frame into stages
  std::vector<std::uint32_t> predecessors;   // ascending; transitively reduced
  std::vector<std::uint32_t> successors;     // ascending

  friend bool operator==(const FrameGraphNode&, const FrameGraphNode&) = default;
};

struct FrameGraph {
  std::vector<FrameGraphNode> nodes;              // registration order
  std::vector<std::uint32_t> stage_begin;         // first node of each stage, plus nodes.size()

  std::size_t stage_count() const noexcept { return stage_begin.empty() ? 0 : stage_begin.size() - 1; }
  std::string describe() const;

  friend bool operator==(const FrameGraph&, const FrameGraph&) = default;
};

struct SystemDecl {
  std::string name;
  Access access;
  std::uint32_t stage = 0;
};

// Edge j -> i (j < i, same stage) exactly when i and j conflict and the order is not already
// implied by other edges: conflicting systems run in registration order, everything else is
// free to overlap.
FrameGraph build_frame_graph(const std::vector<SystemDecl>& systems, std::uint32_t stage_count);

}  // namespace halogen::ecs
