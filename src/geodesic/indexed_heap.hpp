// SPDX-License-Identifier: MPL-2.0
// Min-heaps of vertices keyed by distance, with decrease-key: each vertex is in the heap at
// most once, so a sweep pops exactly the vertices it reaches (a lazy heap pops stale copies).
// IndexedHeap (binary) serves the edge Dijkstra, QuaternaryHeap the fast marching.
#pragma once

#include <utility>
#include <vector>

namespace isosym::detail {

class IndexedHeap {
 public:
  void reset(int n) {
    pos_.assign(n, -1);
    key_.clear();
    item_.clear();
  }
  bool empty() const { return item_.empty(); }
  /// Inserts v or lowers its key (keys only ever decrease here).
  void push_or_decrease(int v, double key) {
    int i = pos_[v];
    if (i < 0) {
      i = static_cast<int>(item_.size());
      item_.push_back(v);
      key_.push_back(key);
    }
    sift_up(i, v, key);
  }
  /// Removes and returns the vertex with the smallest key.
  std::pair<double, int> pop() {
    const std::pair<double, int> top(key_[0], item_[0]);
    pos_[top.second] = -2;  // popped
    const int v = item_.back();
    const double key = key_.back();
    item_.pop_back();
    key_.pop_back();
    if (!item_.empty()) sift_down(0, v, key);
    return top;
  }

 private:
  void sift_up(int i, int v, double key) {
    while (i > 0) {
      const int parent = (i - 1) >> 1;
      if (key_[parent] <= key) break;
      place(i, item_[parent], key_[parent]);
      i = parent;
    }
    place(i, v, key);
  }
  void sift_down(int i, int v, double key) {
    const int size = static_cast<int>(item_.size());
    for (;;) {
      int child = 2 * i + 1;
      if (child >= size) break;
      if (child + 1 < size && key_[child + 1] < key_[child]) ++child;
      if (key_[child] >= key) break;
      place(i, item_[child], key_[child]);
      i = child;
    }
    place(i, v, key);
  }
  void place(int i, int v, double key) {
    item_[i] = v;
    key_[i] = key;
    pos_[v] = i;
  }
  std::vector<int> pos_, item_;
  std::vector<double> key_;
};

/// 4-ary min-heap with decrease-key: half the depth of a binary heap (fast marching ran ~15%
/// faster on it than on IndexedHeap), the four children of a node adjacent with key and vertex
/// side by side, and clear() resets only what is left in it, so a march that stops early
/// touches no more than it reached.
class QuaternaryHeap {
 public:
  /// Makes room for vertices [0, n); all positions unset.
  void reset(int n) {
    pos_.assign(n, -1);
    entries_.clear();
  }
  bool empty() const { return entries_.empty(); }
  /// The vertex with the smallest key. \pre !empty()
  int top() const { return entries_[0].v; }
  /// Empties the heap, leaving every position unset (popped vertices already are).
  void clear() {
    for (const Entry& e : entries_) pos_[e.v] = -1;
    entries_.clear();
  }
  /// Inserts v or lowers its key (keys only ever decrease here).
  void push_or_decrease(int v, double key) {
    int i = pos_[v];
    if (i < 0) {
      i = static_cast<int>(entries_.size());
      entries_.push_back({key, v});
    }
    sift_up(i, {key, v});
  }
  /// Removes and returns the vertex with the smallest key.
  std::pair<double, int> pop() {
    const Entry top = entries_[0];
    pos_[top.v] = -1;
    const Entry last = entries_.back();
    entries_.pop_back();
    if (!entries_.empty()) sift_down(last);
    return {top.key, top.v};
  }

 private:
  struct Entry {
    double key;
    int v;
  };
  void sift_up(int i, Entry x) {
    while (i > 0) {
      const int parent = (i - 1) >> 2;
      if (entries_[parent].key <= x.key) break;
      place(i, entries_[parent]);
      i = parent;
    }
    place(i, x);
  }
  void sift_down(Entry x) {
    const int size = static_cast<int>(entries_.size());
    int i = 0;
    for (;;) {
      const int first = 4 * i + 1;
      if (first >= size) break;
      const int last = first + 4 < size ? first + 4 : size;
      int best = first;
      double best_key = entries_[first].key;
      for (int c = first + 1; c < last; ++c)
        if (entries_[c].key < best_key) {
          best_key = entries_[c].key;
          best = c;
        }
      if (best_key >= x.key) break;
      place(i, entries_[best]);
      i = best;
    }
    place(i, x);
  }
  void place(int i, Entry x) {
    entries_[i] = x;
    pos_[x.v] = i;
  }
  std::vector<int> pos_;
  std::vector<Entry> entries_;
};

}  // namespace isosym::detail
