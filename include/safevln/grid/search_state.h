// Per-node search memory shared by the grid planners. It lives in the planner object and is
// reused across queries: a generation counter marks which entries belong to the current query,
// so starting a query costs O(1) instead of clearing width * height entries. The open list is
// an indexed 4-ary heap with decrease-key, so a node is in it at most once.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace safevln {

class GridSearchState {
 public:
  // Prepares for a query on a grid with `num_nodes` padded cells.
  void Begin(size_t num_nodes);

  bool Closed(int i) const { return nodes_[i].closed == generation_; }
  double G(int i) const { return nodes_[i].g; }
  int Parent(int i) const { return nodes_[i].parent; }
  // Planner-defined tag stored with the best parent (JPS: the direction of arrival).
  int Tag(int i) const { return nodes_[i].tag; }

  // Records (g, parent, tag) and queues or re-keys the node if it is new or g improves;
  // closed nodes are never reopened (the octile heuristic is consistent).
  void Relax(int i, double g, double h, int parent, int tag = 0) {
    Node& n = nodes_[i];
    if (n.seen != generation_) {
      n.seen = generation_;
      n.g = g;
      n.parent = parent;
      n.tag = static_cast<int8_t>(tag);
      n.heap_pos = static_cast<int32_t>(open_.size());
      open_.push_back({g + h, static_cast<float>(g), i});
      SiftUp(n.heap_pos);
    } else if (g < n.g && n.closed != generation_) {
      const double f = g + h;
      n.g = g;
      n.parent = parent;
      n.tag = static_cast<int8_t>(tag);
      open_[n.heap_pos].f = f;
      open_[n.heap_pos].g = static_cast<float>(g);
      SiftUp(n.heap_pos);
    }
  }

  // Removes and closes the open node with the smallest f (ties: larger g); -1 when empty.
  int PopBest();

 private:
  struct Node {
    uint32_t seen = 0;
    uint32_t closed = 0;
    int32_t parent = -1;
    int32_t heap_pos = -1;
    double g = 0.0;
    int8_t tag = 0;
  };
  // 16 bytes; g is only a tie-breaker, so float precision is enough for it.
  struct OpenItem {
    double f;
    float g;
    int32_t index;
  };
  // Heap order: smallest f on top; among equal f the larger g (deeper nodes first, which
  // expands fewer nodes on open grids).
  static bool Before(const OpenItem& a, const OpenItem& b) {
    return a.f < b.f || (a.f == b.f && a.g > b.g);
  }
  void SiftUp(int pos);
  void SiftDown(int pos);

  std::vector<Node> nodes_;
  std::vector<OpenItem> open_;
  uint32_t generation_ = 0;
};

}  // namespace safevln
