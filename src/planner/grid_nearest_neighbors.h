#pragma once
// Exact nearest neighbours in (north, east, h) on a uniform hash grid. Unlike
// OMPL's GNAT it uses no random numbers, so a seed alone fixes the plan, and
// radius queries (SST's selection and pruning) touch only nearby cells.

#include <ompl/datastructures/NearestNeighbors.h>
#include <ompl/util/Exception.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <unordered_map>
#include <utility>
#include <vector>

namespace dzbrief {

template <typename T>
class GridNearestNeighbors : public ompl::NearestNeighbors<T> {
 public:
  using Key = std::function<std::array<double, 3>(const T&)>;

  /// `key` gives an element's (north, east, h); the distance function set by
  /// the planner must be the Euclidean distance between keys.
  GridNearestNeighbors(Key key, double cell_m) : key_(std::move(key)), cell_(cell_m) {}

  bool reportsSortedResults() const override { return true; }
  void clear() override {
    cells_.clear();
    all_.clear();
  }
  void add(const T& data) override {
    const Cell c = cellOf(data);
    for (int d = 0; d < 3; ++d) {
      lo_[d] = all_.empty() ? c[d] : std::min(lo_[d], c[d]);
      hi_[d] = all_.empty() ? c[d] : std::max(hi_[d], c[d]);
    }
    all_.emplace_back(key_(data), data);
    cells_[c].push_back(data);
  }
  bool remove(const T& data) override {
    auto it = cells_.find(cellOf(data));
    if (it == cells_.end()) return false;
    auto& v = it->second;
    auto pos = std::find(v.begin(), v.end(), data);
    if (pos == v.end()) return false;
    v.erase(pos);
    if (v.empty()) cells_.erase(it);
    const auto entry = std::find_if(all_.begin(), all_.end(), [&](const auto& e) { return e.second == data; });
    if (entry != all_.end()) all_.erase(entry);
    return true;
  }
  T nearest(const T& data) const override {
    std::vector<T> out;
    nearestK(data, 1, out);
    if (out.empty()) throw ompl::Exception("GridNearestNeighbors: no elements");
    return out.front();
  }
  void nearestK(const T& data, std::size_t k, std::vector<T>& nbh) const override {
    nbh.clear();
    if (k == 0 || all_.empty()) return;
    const Cell c = cellOf(data);
    std::vector<std::pair<double, T>> found;
    // Grow a shell of cells until k elements are known and no unvisited cell
    // can hold anything closer than the k-th.
    for (long ring = 0;; ++ring) {
      if (shellSize(c, ring) > cells_.size()) {
        // A sample far from the tree: the shells would look up more empty
        // cells than there are occupied ones, so scan every element's stored
        // key instead (a flat array: far cheaper than the lookups).
        const auto p = key_(data);
        found.clear();
        for (const auto& [q, e] : all_) {
          const double dn = q[0] - p[0], de = q[1] - p[1], dh = q[2] - p[2];
          found.emplace_back(std::sqrt(dn * dn + de * de + dh * dh), e);
        }
        break;
      }
      forShell(c, ring, [&](const std::vector<T>& cell) {
        for (const T& e : cell) found.emplace_back(this->distFun_(data, e), e);
      });
      std::size_t kk = std::min(k, found.size());
      if (kk > 0) {
        std::partial_sort(found.begin(), found.begin() + kk, found.end(), byDistance);
        // Anything in ring r+1 or beyond is at least r * cell away.
        if (kk == k && found[kk - 1].first <= ring * cell_) break;
      }
      if (found.size() == all_.size()) break;
    }
    std::size_t kk = std::min(k, found.size());
    std::partial_sort(found.begin(), found.begin() + kk, found.end(), byDistance);
    for (std::size_t i = 0; i < kk; ++i) nbh.push_back(found[i].second);
  }
  void nearestR(const T& data, double radius, std::vector<T>& nbh) const override {
    nbh.clear();
    const auto p = key_(data);
    std::array<long, 3> lo, hi;
    for (int d = 0; d < 3; ++d) {
      lo[d] = index(p[d] - radius);
      hi[d] = index(p[d] + radius);
    }
    std::vector<std::pair<double, T>> found;
    for (long i = lo[0]; i <= hi[0]; ++i)
      for (long j = lo[1]; j <= hi[1]; ++j)
        for (long m = lo[2]; m <= hi[2]; ++m) {
          auto it = cells_.find({i, j, m});
          if (it == cells_.end()) continue;
          for (const T& e : it->second) {
            double dist = this->distFun_(data, e);
            if (dist <= radius) found.emplace_back(dist, e);
          }
        }
    std::sort(found.begin(), found.end(), byDistance);
    for (auto& f : found) nbh.push_back(f.second);
  }
  std::size_t size() const override { return all_.size(); }
  void list(std::vector<T>& data) const override {
    data.clear();
    data.reserve(all_.size());
    for (const auto& [cell, items] : cells_) data.insert(data.end(), items.begin(), items.end());
  }

 private:
  using Cell = std::array<long, 3>;
  struct CellHash {
    std::size_t operator()(const Cell& c) const {
      return static_cast<std::size_t>(c[0] * 73856093L ^ c[1] * 19349663L ^ c[2] * 83492791L);
    }
  };
  static bool byDistance(const std::pair<double, T>& a, const std::pair<double, T>& b) {
    return a.first < b.first;
  }
  long index(double v) const { return static_cast<long>(std::floor(v / cell_)); }
  Cell cellOf(const T& data) const {
    const auto p = key_(data);
    return {index(p[0]), index(p[1]), index(p[2])};
  }
  // The number of cells forShell(c, ring) looks up.
  std::size_t shellSize(const Cell& c, long ring) const {
    auto box = [&](long r) {
      std::size_t n = 1;
      for (int d = 0; d < 3; ++d) {
        const long a = std::max(-r, lo_[d] - c[d]), b = std::min(r, hi_[d] - c[d]);
        if (a > b) return std::size_t{0};
        n *= static_cast<std::size_t>(b - a + 1);
      }
      return n;
    };
    return ring == 0 ? box(0) : box(ring) - box(ring - 1);
  }
  // Visits the occupied cells at Chebyshev distance `ring` from c, limited
  // to the box of cells that ever held an element.
  template <typename F>
  void forShell(const Cell& c, long ring, F&& visit) const {
    auto range = [&](int d, long& a, long& b) {
      a = std::max(-ring, lo_[d] - c[d]);
      b = std::min(ring, hi_[d] - c[d]);
      return a <= b;
    };
    long i0, i1, j0, j1, m0, m1;
    if (!range(0, i0, i1) || !range(1, j0, j1) || !range(2, m0, m1)) return;
    auto look = [&](long i, long j, long m) {
      auto it = cells_.find({c[0] + i, c[1] + j, c[2] + m});
      if (it != cells_.end()) visit(it->second);
    };
    for (long i = i0; i <= i1; ++i)
      for (long j = j0; j <= j1; ++j) {
        if (std::labs(i) == ring || std::labs(j) == ring) {
          for (long m = m0; m <= m1; ++m) look(i, j, m);
        } else {
          if (m0 == -ring) look(i, j, -ring);
          if (m1 == ring && ring != 0) look(i, j, ring);
        }
      }
  }

  Key key_;
  double cell_;
  std::unordered_map<Cell, std::vector<T>, CellHash> cells_;
  std::vector<std::pair<std::array<double, 3>, T>> all_;  // every element with its key, in insertion order
  Cell lo_{}, hi_{};  // box of cells that ever held an element
};

}  // namespace dzbrief
