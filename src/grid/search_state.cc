#include "safevln/grid/search_state.h"

#include <algorithm>

namespace safevln {
namespace {
// A 4-ary heap is shallower than a binary one; sift-down compares siblings that share a cache
// line.
constexpr int kArity = 4;
}  // namespace

void GridSearchState::Begin(size_t num_nodes) {
  if (nodes_.size() < num_nodes) nodes_.resize(num_nodes);
  open_.clear();
  if (++generation_ == 0) {
    // Wrapped around: stale marks could equal the new generation, so clear them once.
    std::fill(nodes_.begin(), nodes_.end(), Node{});
    generation_ = 1;
  }
}

void GridSearchState::SiftUp(int pos) {
  const OpenItem item = open_[pos];
  while (pos > 0) {
    const int up = (pos - 1) / kArity;
    if (!Before(item, open_[up])) break;
    open_[pos] = open_[up];
    nodes_[open_[pos].index].heap_pos = pos;
    pos = up;
  }
  open_[pos] = item;
  nodes_[item.index].heap_pos = pos;
}

void GridSearchState::SiftDown(int pos) {
  const int size = static_cast<int>(open_.size());
  const OpenItem item = open_[pos];
  for (;;) {
    const int first = kArity * pos + 1;
    if (first >= size) break;
    const int last = std::min(first + kArity, size);
    int best = first;
    for (int c = first + 1; c < last; ++c) {
      if (Before(open_[c], open_[best])) best = c;
    }
    if (!Before(open_[best], item)) break;
    open_[pos] = open_[best];
    nodes_[open_[pos].index].heap_pos = pos;
    pos = best;
  }
  open_[pos] = item;
  nodes_[item.index].heap_pos = pos;
}

int GridSearchState::PopBest() {
  if (open_.empty()) return -1;
  const int best = open_[0].index;
  open_[0] = open_.back();
  open_.pop_back();
  if (!open_.empty()) SiftDown(0);
  nodes_[best].closed = generation_;
  return best;
}

}  // namespace safevln
