// planet::client::Client — what a game links to stream a planet: each frame it is told the
// camera, and answers with the tiles to draw now. It selects the restricted cut of
// proto/lod.h, wants the selected tiles it lacks (priority: screen-space error; hidden tiles far
// below), cancels wants the cut no longer needs, and draws the nearest loaded ancestor where a
// tile has not arrived yet, coarsening where that would break the restriction, so that every
// drawn cut is a complete, crack-free (with skirts) cover. The four faces (level 1) are loaded by
// Connect and pinned, so there is always something to fall back on.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include "planet/client/planet_metadata.h"
#include "planet/client/queries.h"
#include "planet/client/tile_cache.h"
#include "planet/client/transport.h"
#include "planet/generator/planet.h"
#include "planet/proto/lod.h"

namespace planet::client {

enum class TransportKind {
  kAuto,    // the stream; HTTP if the upgrade fails
  kStream,  // the stream only
  kHttp,    // HTTP only
};

struct ClientOptions {
  std::string server = "http://127.0.0.1:8080";
  uint64_t seed = 0;
  std::string planet_query;  // extra planet parameters: "roughness=0.5&water=0.3"
  TransportKind transport = TransportKind::kAuto;
  proto::Format format = kDefaultTile.format;
  bool skirts = kDefaultTile.skirts;  // (never for the root, which has no border)
  proto::LodOptions lod;  // lod.tile_depth is the tile depth; occluder from the planet if 0
  size_t cache_bytes = size_t{256} << 20;
  int http_connections = 4;
  size_t stream_max_outstanding = 256;
  std::chrono::milliseconds connect_timeout{5000};
  std::chrono::milliseconds base_timeout{60000};  // for the four faces in Connect
  // Called from Update, on its thread, once per tile that arrived.
  std::function<void(const TileKey&, const TilePtr&)> on_tile;
};

struct DrawnTile {
  Path path;
  TilePtr tile;
  bool visible = true;
};

struct Frame {
  std::vector<DrawnTile> tiles;  // the drawn cut, in path order
  size_t selected = 0;           // nodes of the selected cut
  size_t missing = 0;            // selected nodes not loaded (drawn coarser)
  size_t in_flight = 0;          // wants pending after this update
  int max_level = 0;             // deepest drawn level
  size_t triangles = 0;          // of the drawn tiles, skirts included
  proto::CutCheck check;         // CheckCut of the drawn cut
};

struct ClientStats {
  uint64_t tiles_requested = 0;
  uint64_t tiles_received = 0;
  uint64_t tiles_cancelled = 0;
  uint64_t tiles_failed = 0;       // tile errors (wanted again later)
  uint64_t late_tiles = 0;         // arrived after their want was cancelled
  uint64_t bytes = 0;              // encoded tile bytes received
  std::vector<double> latency_ms;  // want → arrival of every received tile, in arrival order
};

class Client {
 public:
  // Fetches the planet's metadata, opens the transport and loads the four faces. Errors:
  // unavailable when the server cannot be reached (or, for kStream, declines the stream);
  // invalid_argument for a bad server URL or options; the faces' error if they fail.
  static StatusOr<std::unique_ptr<Client>> Connect(const ClientOptions& options);
  ~Client();
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  // Takes in the tiles that arrived (calling on_tile), selects the cut for `camera`, wants and
  // cancels accordingly, and returns what to draw: always a complete restricted cover.
  Frame Update(const proto::Camera& camera);

  ClientStats stats() const { return stats_; }
  TransportStats transport_stats() const { return transport_->stats(); }
  const char* transport_name() const { return transport_->name(); }
  const PlanetMetadata& planet() const { return meta_; }
  // Height, ray and lattice queries on this planet, computed locally (queries.h).
  LocalQueries queries() const { return LocalQueries(planet_); }
  const TileCache& cache() const { return cache_; }
  const proto::LodOptions& lod_options() const { return lod_; }

 private:
  struct Want {
    uint32_t id = 0;
    double priority = 0;
    Clock::time_point wanted_at;
  };
  Client(const ClientOptions& options, PlanetMetadata meta, generator::Planet planet);
  TileKey KeyOf(Path path) const;
  void OnArrival(TileArrival arrival);  // transport thread
  void TakeArrivals();                  // Update's thread
  // Wants what `cut` lacks (and the frontier towards it, given a camera); cancels the rest.
  void Request(const std::vector<proto::SelectedNode>& cut, const proto::Camera* camera);

  ClientOptions options_;
  PlanetMetadata meta_;
  generator::Planet planet_;
  proto::LodOptions lod_;
  TileCache cache_;
  std::unique_ptr<Transport> transport_;
  std::unordered_map<Path, Want> wants_;  // by path: at most one want per node
  std::unordered_map<uint32_t, Path> want_paths_;
  std::unordered_map<Path, Clock::time_point> retry_after_;  // failed tiles wait a little
  uint32_t next_id_ = 1;
  ClientStats stats_;
  std::mutex inbox_mutex_;
  std::condition_variable inbox_cv_;
  std::deque<TileArrival> inbox_;
};

// The drawn cut for a selected cut (a complete cover of level >= 1) given what is loaded:
// each selected node is replaced by its nearest loaded ancestor (or itself), nodes inside another
// drawn node dropped, then nodes coarsened (to loaded ancestors) wherever a neighbour is two or
// more levels coarser, until the cut is restricted. Precondition: the four faces are loaded.
std::vector<Path> DrawableCut(const std::vector<Path>& selected,
                              const std::function<bool(Path)>& loaded);

// The occluder radius for horizon culling from the measured heights: 1 + min_height, less the
// most the levels below the measurement (proto::kPlanetInfoLeafLevel) can still lower it and
// the most a flat leaf of the coarsest drawn tiles (level 1 + tile_depth) dips below its corners.
double OccluderRadius(const generator::Planet& planet, const proto::PlanetInfo& info,
                      int tile_depth);

}  // namespace planet::client
