// Frame-graph construction; see frame_graph.h.
#include "halogen/ecs/frame_graph.h"

#include <algorithm>

namespace halogen::ecs {

FrameGraph build_frame_graph(const std::vector<SystemDecl>& systems, std::uint32_t stage_count) {
  FrameGraph g;
  const std::size_t n = systems.size();
  g.nodes.resize(n);
  // ancestors[i][j]: j must finish before i starts. n is tens of systems; bytes are fine.
  std::vector<std::vector<char>> ancestors(n, std::vector<char>(n, 0));
  for (std::size_t i = 0; i < n; ++i) {
    FrameGraphNode& node = g.nodes[i];
    node.name = systems[i].name;
    node.stage = systems[i].stage;
    std::vector<char>& covered = ancestors[i];
    // Descending: a later predecessor k already implies every conflict j < k it depends on.
    for (std::size_t j = i; j-- > 0;) {
      if (systems[j].stage != node.stage || covered[j]) continue;
      if (!systems[i].access.conflicts_with(systems[j].access)) continue;
      node.predecessors.push_back(static_cast<std::uint32_t>(j));
      covered[j] = 1;
      for (std::size_t a = 0; a < j; ++a) covered[a] |= ancestors[j][a];
    }
    std::sort(node.predecessors.begin(), node.predecessors.end());
    for (std::uint32_t p : node.predecessors) g.nodes[p].successors.push_back(static_cast<std::uint32_t>(i));
  }
  g.stage_begin.assign(stage_count + 1, static_cast<std::uint32_t>(n));
  for (std::uint32_t s = 0; s <= stage_count; ++s) {
    for (std::size_t i = 0; i < n; ++i) {
      if (systems[i].stage >= s) {
        g.stage_begin[s] = static_cast<std::uint32_t>(i);
        break;
      }
    }
  }
  g.stage_begin[stage_count] = static_cast<std::uint32_t>(n);
  return g;
}

std::string FrameGraph::describe() const {
  std::string out;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const FrameGraphNode& node = nodes[i];
    // Appends piecewise: g++ 12 warns (-Wrestrict, a false positive) on "lit" + string chains.
    out += '[';
    out += std::to_string(node.stage);
    out += "] ";
    out += std::to_string(i);
    out += ' ';
    out += node.name;
    out += " <-";
    for (std::uint32_t p : node.predecessors) {
      out += ' ';
      out += std::to_string(p);
    }
    out += '\n';
  }
  return out;
}

}  // namespace halogen::ecs
