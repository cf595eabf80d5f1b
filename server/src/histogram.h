// A Prometheus histogram: cumulative bucket counts over fixed upper bounds, a count and a sum
// (the latency of requests by route, the time of generations; metrics.cc renders them).
// Not synchronised: its owner guards it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace planet::server {

class Histogram {
 public:
  // `bounds`: the buckets' upper bounds, ascending (they must outlive the histogram).
  explicit Histogram(std::span<const double> bounds) : bounds_(bounds), counts_(bounds.size(), 0) {}

  void Observe(double value) {
    for (size_t i = 0; i < bounds_.size(); ++i) {
      if (value <= bounds_[i]) ++counts_[i];
    }
    ++count_;
    sum_ += value;
  }

  // Adds observations counted apart: `per_bucket[i]` of them fell in bucket i alone (not
  // cumulative), `per_bucket[bounds().size()]` above the last bound; `sum` is their sum.
  void Add(std::span<const uint64_t> per_bucket, double sum) {
    uint64_t below = 0;
    for (size_t i = 0; i < bounds_.size(); ++i) {
      below += per_bucket[i];
      counts_[i] += below;
    }
    count_ += below + per_bucket[bounds_.size()];
    sum_ += sum;
  }

  std::span<const double> bounds() const { return bounds_; }
  // Observations <= bounds()[i] (cumulative, as Prometheus has it).
  const std::vector<uint64_t>& counts() const { return counts_; }
  uint64_t count() const { return count_; }
  double sum() const { return sum_; }

 private:
  std::span<const double> bounds_;
  std::vector<uint64_t> counts_;
  uint64_t count_ = 0;
  double sum_ = 0;
};

}  // namespace planet::server
