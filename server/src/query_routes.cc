// The query routes: SurfaceAt, Raycast and the lattice behind HTTP. Everything is computed on
// the generation pool; the I/O thread only parses the target and checks the method.
#include "query_routes.h"

#include <string>
#include <vector>

#include "heights_body.h"
#include "planet/generator/lattice.h"
#include "planet/generator/surface.h"
#include "planet/proto/lattice_format.h"
#include "planet/proto/query_json.h"
#include "reply_headers.h"

namespace planet::server {
namespace {

using Kind = QueryTarget::Kind;

const char* QueryRouteName(Kind kind) {
  switch (kind) {
    case Kind::kHeight:
      return "height";
    case Kind::kHeights:
      return "heights";
    case Kind::kRaycast:
      return "raycast";
    case Kind::kLatticeJson:
    case Kind::kLatticeBinary:
      return "lattice";
  }
  return "query";
}

}  // namespace

bool TakesQueryBody(http::verb method, std::string_view target) {
  if (method != http::verb::post) return false;
  auto parsed = ParseTarget(target);
  return parsed.ok() && parsed->route == Route::kQuery && parsed->query.kind == Kind::kHeights;
}

RequestInfo DescribeRequest(const http::request<http::string_body>& request) {
  RequestInfo info = DescribeRequest(http::request<http::empty_body>(request.base()));
  info.body = request.body();
  return info;
}

void QueryRoutes::Handle(const Api& api, TileService& tiles, const RequestInfo& request,
                         const ParsedTarget& target, std::function<void(Reply)> send) {
  const char* route = QueryRouteName(target.query.kind);
  auto routed = [send = std::move(send), route](Reply reply) {
    reply.route = route;
    send(std::move(reply));
  };
  const bool wants_post = target.query.kind == Kind::kHeights;
  if (wants_post != (request.method == http::verb::post)) {
    Reply reply = api.ErrorReply(request, http::status::method_not_allowed, "method_not_allowed",
                                 wants_post ? "heights takes a POST with a JSON body"
                                            : "this resource is read with GET or HEAD");
    reply.message.set(http::field::allow, wants_post ? "POST, OPTIONS" : "GET, HEAD, OPTIONS");
    routed(std::move(reply));
    return;
  }
  auto task = [&api, request, target, routed] {
    // On a worker thread: nothing may escape, and the client gets an answer whatever happens.
    try {
      routed(Compute(api, request, target));
    } catch (...) {
      routed(api.InternalError(request));
    }
  };
  if (!tiles.Submit(task)) {
    routed(api.ErrorReply(request, Status::Unavailable("the server is busy; retry shortly")));
  }
}

Reply QueryRoutes::Compute(const Api& api, const RequestInfo& request, const ParsedTarget& target) {
  auto planet = generator::Planet::Create(target.planet.params);
  if (!planet.ok()) return api.ErrorReply(request, planet.status());
  const QueryTarget& q = target.query;
  switch (q.kind) {
    case Kind::kHeight: {
      auto surface = generator::SurfaceAt(*planet, q.dir, q.level);
      if (!surface.ok()) return api.ErrorReply(request, surface.status());
      return api.JsonReply(request, proto::SurfacePointJson(*surface), true);
    }
    case Kind::kRaycast: {
      auto hit = generator::Raycast(*planet, q.origin, q.dir, q.level, q.max_distance);
      if (!hit.ok()) return api.ErrorReply(request, hit.status());
      return api.JsonReply(request, proto::RayHitJson(*hit), true);
    }
    case Kind::kLatticeJson:
    case Kind::kLatticeBinary: {
      auto lattice = generator::BuildLattice(*planet, q.level);
      if (!lattice.ok()) return api.ErrorReply(request, lattice.status());
      const bool json = q.kind == Kind::kLatticeJson;
      Reply reply = api.TextReply(request, http::status::ok,
                                  json ? "application/json" : "application/octet-stream",
                                  json ? proto::EncodeLatticeJson(*lattice, target.planet.params)
                                       : proto::EncodeLatticeBinary(*lattice, target.planet.params),
                                  json);
      reply.message.set(http::field::cache_control, kImmutable);
      return reply;
    }
    case Kind::kHeights:
      return Heights(api, request, *planet);
  }
  return api.InternalError(request);
}

Reply QueryRoutes::Heights(const Api& api, const RequestInfo& request,
                           const generator::Planet& planet) {
  HeightsBody body = ParseHeightsBody(request.body, kMaxHeightsDirections);
  if (!body.status.ok()) return api.ErrorReply(request, body.status);
  if (body.too_many) {
    return api.ErrorReply(
        request, http::status::payload_too_large, "payload_too_large",
        "at most " + std::to_string(kMaxHeightsDirections) + " directions per request");
  }
  // The first bad entry answers, whether malformed or a direction SurfaceAt refuses.
  const auto surfaces = generator::SurfaceAtBatch(planet, body.dirs, body.level);
  std::vector<double> heights;
  heights.reserve(surfaces.size());
  for (size_t i = 0; i < surfaces.size(); ++i) {
    if (!surfaces[i].ok()) {
      return api.ErrorReply(
          request, Status(surfaces[i].status().code(),
                          "dirs[" + std::to_string(i) + "]: " + surfaces[i].status().message()));
    }
    heights.push_back(surfaces[i]->height);
  }
  if (body.malformed != HeightsBody::kNone) {
    return api.ErrorReply(
        request,
        Status::InvalidArgument("dirs[" + std::to_string(body.malformed) + "] must be [x,y,z]"));
  }
  return api.JsonReply(request, proto::HeightsJson(heights), false);
}

}  // namespace planet::server
