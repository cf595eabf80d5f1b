// Planet metadata: one synchronous HTTP GET (Beast, with a deadline) and its JSON.
#include "planet/client/planet_metadata.h"

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <nlohmann/json.hpp>

#include "transport_core.h"

namespace planet::client {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using nlohmann::json;

StatusOr<double> Number(const json& object, const char* name) {
  auto it = object.find(name);
  if (it == object.end() || !it->is_number()) {
    return Status::InvalidArgument(std::string("planet metadata: no number `") + name + "`");
  }
  return it->get<double>();
}

StatusOr<std::string> Text(const json& object, const char* name) {
  auto it = object.find(name);
  if (it == object.end() || !it->is_string()) {
    return Status::InvalidArgument(std::string("planet metadata: no string `") + name + "`");
  }
  return it->get<std::string>();
}

// One request on a fresh connection, all within `timeout`.
StatusOr<http::response<http::string_body>> Get(const ServerAddress& address,
                                                const std::string& target,
                                                std::chrono::milliseconds timeout) {
  net::io_context ioc;
  beast::tcp_stream stream(ioc);
  beast::error_code result;
  http::request<http::empty_body> request{http::verb::get, target, 11};
  request.set(http::field::host, address.HostHeader());
  request.set(http::field::user_agent, "planet-client");
  beast::flat_buffer buffer;
  http::response<http::string_body> response;
  tcp::resolver resolver(ioc);
  const auto endpoints = resolver.resolve(address.host, address.port, result);
  if (result)
    return Status::Unavailable("cannot resolve " + address.host + ": " + result.message());
  const char* step = "connect to";
  stream.expires_after(timeout);
  stream.async_connect(endpoints, [&](beast::error_code ec, const tcp::endpoint&) {
    if (ec) {
      result = ec;
      return;
    }
    step = "send to";
    http::async_write(stream, request, [&](beast::error_code e, size_t) {
      if (e) {
        result = e;
        return;
      }
      step = "read from";
      http::async_read(stream, buffer, response, [&](beast::error_code r, size_t) { result = r; });
    });
  });
  ioc.run();
  if (result) {
    return Status::Unavailable(std::string("cannot ") + step + " " + address.HostHeader() + ": " +
                               result.message());
  }
  return response;
}

}  // namespace

std::string PlanetTarget(uint64_t seed, const std::string& query) {
  std::string target = "/v1/planets/" + std::to_string(seed);
  if (!query.empty()) target += "?" + query;
  return target;
}

StatusOr<PlanetMetadata> ParsePlanetMetadata(std::string_view text) {
  const json doc = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (!doc.is_object()) return Status::InvalidArgument("planet metadata is not a JSON object");
  PlanetMetadata meta;
  auto seed = doc.find("seed");
  if (seed == doc.end() || !seed->is_number_unsigned()) {
    return Status::InvalidArgument("planet metadata: no integer `seed`");
  }
  meta.info.params.seed = seed->get<uint64_t>();
  struct Field {
    const char* name;
    double* out;
  };
  for (const Field& field :
       {Field{"roughness", &meta.info.params.roughness},
        Field{"variance", &meta.info.params.variance},
        Field{"water_fraction", &meta.info.water_fraction},
        Field{"sea_level", &meta.info.sea_level}, Field{"min_height", &meta.info.min_height},
        Field{"max_height", &meta.info.max_height}}) {
    auto value = Number(doc, field.name);
    if (!value.ok()) return value.status();
    *field.out = *value;
  }
  // The fine-scale schedule: detail_level (absent from older servers: off), and detail_roughness
  // with it when it is on. The client's bounds and clearance need the schedule's Δh.
  if (auto level = doc.find("detail_level"); level != doc.end()) {
    if (!level->is_number_unsigned() || level->get<uint64_t>() > 30) {
      return Status::InvalidArgument("planet metadata: `detail_level` is not an integer 0..30");
    }
    meta.info.params.detail_level = level->get<int>();
    if (meta.info.params.detail_level > 0) {
      auto value = Number(doc, "detail_roughness");
      if (!value.ok()) return value.status();
      meta.info.params.detail_roughness = *value;
    }
  }
  if (auto planet = generator::Planet::Create(meta.info.params); !planet.ok()) {
    return Status::InvalidArgument("planet metadata: " + planet.status().message());
  }
  auto urls = doc.find("urls");
  if (urls == doc.end() || !urls->is_object()) {
    return Status::InvalidArgument("planet metadata: no object `urls`");
  }
  auto planet = Text(*urls, "planet");
  auto tile = Text(*urls, "tile");
  auto skirts = Text(*urls, "tile_with_skirts");
  for (const auto* field : {&planet, &tile, &skirts}) {
    if (!field->ok()) return field->status();
  }
  meta.planet_target = *planet;
  meta.tile_template = *tile;
  meta.tile_with_skirts_template = *skirts;
  const size_t query = meta.planet_target.find('?');
  meta.stream_target = meta.planet_target.substr(0, query) + "/stream" +
                       (query == std::string::npos ? "" : meta.planet_target.substr(query));
  return meta;
}

StatusOr<PlanetMetadata> FetchPlanet(const ServerAddress& address, const std::string& target,
                                     std::chrono::milliseconds timeout) {
  std::string current = target;
  for (int redirects = 0; redirects <= 3; ++redirects) {
    auto response = Get(address, current, timeout);
    if (!response.ok()) return response.status();
    const unsigned code = response->result_int();
    if (code == 301 || code == 302 || code == 307 || code == 308) {
      current = std::string((*response)[http::field::location]);
      continue;
    }
    if (code != 200) {
      return StatusOfHttpReply(code, response->body(),
                               "GET " + current + ": HTTP " + std::to_string(code) + " " +
                                   response->body().substr(0, 300));
    }
    return ParsePlanetMetadata(response->body());
  }
  return Status::InvalidArgument("too many redirects for " + target);
}

}  // namespace planet::client
