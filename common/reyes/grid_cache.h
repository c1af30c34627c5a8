#pragma once
// Shaded, projected grids kept for neighbouring buckets: a grid that spans several buckets
// is diced and shaded once. Keyed by (primitive, parameter range), which is the same from
// every bucket because split decisions never depend on the bucket. Bounded in bytes (least
// recently used grids go first) and safe to share between threads.
#include <atomic>
#include <cstdint>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <tuple>

#include "common/reyes/grid.h"
#include "common/reyes/piece.h"

namespace reyes {

class GridCache {
 public:
  using Key = std::tuple<uint32_t, double, double, double, double>;
  explicit GridCache(size_t max_bytes = 256u << 20) : max_bytes_(max_bytes) {}

  static Key key_of(uint32_t prim, const ParamRange& r) { return {prim, r.u0, r.u1, r.v0, r.v1}; }
  std::shared_ptr<const Grid> find(const Key& k);
  // Stores a freshly shaded grid. Returns true when this key had been shaded before (the
  // grid was evicted, or another thread shaded it at the same time): work done twice.
  bool insert(const Key& k, std::shared_ptr<const Grid> g);

  uint64_t hits() const { return hits_; }
  uint64_t shaded() const { return shaded_; }
  uint64_t shaded_again() const { return shaded_again_; }

 private:
  struct Entry {
    std::shared_ptr<const Grid> grid;
    size_t bytes;
    std::list<Key>::iterator lru;
  };
  size_t max_bytes_;
  std::mutex mu_;
  std::map<Key, Entry> entries_;
  std::list<Key> lru_;  // most recent first
  std::set<Key> ever_;  // every key shaded so far, to count repeats
  size_t bytes_ = 0;
  std::atomic<uint64_t> hits_{0}, shaded_{0}, shaded_again_{0};
};

size_t grid_bytes(const Grid& g);

}  // namespace reyes
