// The query routes (docs/api.md, "Queries"): heights, rays and the lattice, computed on the
// generation workers (never on the I/O threads) and answered as JSON or the lattice binary.
#pragma once

#include <boost/beast/http.hpp>
#include <cstddef>
#include <functional>
#include <string_view>

#include "api.h"
#include "request.h"
#include "tile_service.h"

namespace planet::server {

// POST heights: the largest body and the most directions in it (beyond either: 413).
inline constexpr size_t kMaxHeightsBodyBytes = size_t{1} << 20;
inline constexpr size_t kMaxHeightsDirections = 10000;
// The deepest lattice served: 32,770 vertices, 1.8 MB binary, about 5 MB of JSON.
inline constexpr int kMaxServedLatticeLevel = 8;

// Whether a request with this method and target is the one that carries a body (POST heights),
// so that the session reads it (up to kMaxHeightsBodyBytes) instead of refusing it.
bool TakesQueryBody(http::verb method, std::string_view target);

// DescribeRequest for a request read with its body (RequestInfo::body).
RequestInfo DescribeRequest(const http::request<http::string_body>& request);

class QueryRoutes {
 public:
  // Answers a kQuery target: checks the method (POST for heights, GET or HEAD for the rest),
  // then computes on the generation pool and calls `send` once from there, or at once with 503
  // when the pool's queue is full. Answers that are a pure function of the URL are immutable.
  static void Handle(const Api& api, TileService& tiles, const RequestInfo& request,
                     const ParsedTarget& target, std::function<void(Reply)> send);

 private:
  static Reply Compute(const Api& api, const RequestInfo& request, const ParsedTarget& target);
  static Reply Heights(const Api& api, const RequestInfo& request, const generator::Planet& planet);
};

}  // namespace planet::server
