#include "stream_session.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "planet/proto/lod.h"

namespace planet::server {
StreamSession::StreamSession(beast::tcp_stream stream, Server::State& state, PlanetKey planet,
                             RequestInfo info)
    : ws_(std::move(stream)),
      write_timer_(ws_.get_executor()),
      state_(state),
      planet_(planet),
      info_(std::move(info)),
      start_(std::chrono::steady_clock::now()) {
  state_.connections.fetch_add(1, std::memory_order_relaxed);
  state_.metrics.StreamOpened();
}

StreamSession::~StreamSession() {
  LogEnd();
  state_.metrics.AddStreamQueuedBytes(-static_cast<int64_t>(queued_bytes_));
  state_.metrics.StreamClosed();
  state_.connections.fetch_sub(1, std::memory_order_relaxed);
  state_.UnregisterStreams();
}

void StreamSession::Start(http::request<http::empty_body> request) {
  beast::get_lowest_layer(ws_).expires_never();  // the websocket's own timeouts from here
  websocket::stream_base::timeout timeout{};
  timeout.handshake_timeout = state_.config.header_timeout;
  timeout.idle_timeout = std::chrono::seconds(60);  // pinged when quiet; no pong: closed
  timeout.keep_alive_pings = true;
  ws_.set_option(timeout);
  ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& response) {
    response.set(http::field::server, "planet-server");
  }));
  ws_.read_message_max(kMaxMessageBytes);
  ws_.auto_fragment(false);
  net::dispatch(ws_.get_executor(), [self = shared_from_this(), request = std::move(request)] {
    self->ws_.async_accept(request, [self](beast::error_code ec) { self->OnAccept(ec); });
  });
}

void StreamSession::Drain() {
  net::dispatch(ws_.get_executor(), [self = shared_from_this()] {
    self->CloseWith(websocket::close_code::going_away, "the server is shutting down");
  });
}

void StreamSession::OnAccept(beast::error_code ec) {
  if (ec) {
    closing_ = true;
    return;  // the handshake failed; the session ends with its handlers
  }
  if (state_.draining.load()) {
    CloseWith(websocket::close_code::going_away, "the server is shutting down");
    return;
  }
  open_ = true;
  SendHello();
  DoRead();
}

void StreamSession::SendHello() {
  state_.tiles.GetPlanet(planet_, [self = shared_from_this()](StatusOr<proto::PlanetInfo> info) {
    net::post(self->ws_.get_executor(), [self, info = std::move(info)] {
      if (!info.ok()) {
        self->Enqueue(TextFrame(StreamErrorText(generator::StatusCodeName(info.status().code()),
                                                info.status().message())));
        self->CloseWith(websocket::close_code::try_again_later, "the planet is unavailable");
        return;
      }
      const nlohmann::ordered_json limits{
          {"max_message_bytes", kMaxMessageBytes},
          {"max_pending_wants", kMaxPendingWants},
          {"max_generating", kMaxGenerating},
          {"max_queued_bytes", self->state_.config.stream_max_queued_bytes},
          {"write_timeout_ms", self->state_.config.stream_write_timeout.count()},
          {"max_errors", kMaxErrors}};
      std::string hello = R"({"type":"hello","version":)" + std::to_string(proto::kStreamVersion) +
                          R"(,"planet":)" + PlanetJsonText(*info, self->planet_) + R"(,"limits":)" +
                          limits.dump() + "}";
      // The hello goes first, ahead of tiles already queued.
      Outgoing out;
      out.text = std::move(hello);
      self->queued_bytes_ += out.size();
      self->state_.metrics.AddStreamQueuedBytes(static_cast<int64_t>(out.size()));
      if (self->writing_ && !self->out_.empty()) {
        self->out_.insert(self->out_.begin() + 1, std::move(out));
      } else {
        self->out_.push_front(std::move(out));
      }
      self->DoWrite();
    });
  });
}

void StreamSession::DoRead() {
  if (closing_) return;
  ws_.async_read(read_buffer_, [self = shared_from_this()](beast::error_code ec, size_t bytes) {
    self->OnRead(ec, bytes);
  });
}

void StreamSession::OnRead(beast::error_code ec, size_t) {
  if (ec) {
    // Closed by the client, too large a message (Beast closes with 1009), a timeout, a reset.
    closing_ = true;
    open_ = false;
    queue_.clear();
    return;
  }
  const std::string text = beast::buffers_to_string(read_buffer_.data());
  read_buffer_.consume(read_buffer_.size());
  if (!ws_.got_text()) {
    Refuse("invalid_argument", "client messages are JSON text frames");
  } else {
    auto message = ParseClientMessage(text, planet_, kMaxPendingWants);
    if (!message.ok()) {
      Refuse(generator::StatusCodeName(message.status().code()), message.status().message());
    } else {
      Handle(*message);
    }
  }
  DoRead();
}

void StreamSession::Refuse(std::string_view code, const std::string& message, bool malformed,
                           const std::vector<uint32_t>& ids) {
  Enqueue(TextFrame(StreamErrorText(code, message, ids)));
  if (malformed && ++errors_ >= kMaxErrors) {
    CloseWith(websocket::close_code::policy_error, "too many malformed messages");
  }
}

void StreamSession::Handle(const ClientMessage& message) {
  if (const auto* want = std::get_if<WantMessage>(&message)) {
    AddWants(*want);
  } else if (const auto* cancel = std::get_if<CancelMessage>(&message)) {
    Cancel(*cancel);
  } else {
    FollowCamera(std::get<CameraMessage>(message));
  }
  Pump();
}

void StreamSession::AddWants(const WantMessage& message) {
  size_t added = 0;
  for (const StreamWant& w : message.tiles) added += wants_.count(w.id) == 0;
  if (wants_.size() + added > kMaxPendingWants) {
    std::vector<uint32_t> ids;
    for (const StreamWant& w : message.tiles) ids.push_back(w.id);
    Refuse("too_many_wants",
           "more than " + std::to_string(kMaxPendingWants) +
               " wants would be pending; the want is refused whole",
           /*malformed=*/false, ids);
    return;
  }
  for (const StreamWant& w : message.tiles) {
    auto it = wants_.find(w.id);
    if (it != wants_.end()) {
      Want& old = it->second;
      if (!old.generating) queue_.erase(old.order);
      if (old.generating && old.key == w.key) {
        old.order.priority = w.priority;  // already on its way
        continue;
      }
      // A new tile (or a new place) for the id: a generation in progress is no longer its.
      wants_.erase(it);
    }
    Want want{w.key, {w.priority, next_seq_++}, false};
    queue_.emplace(want.order, w.id);
    wants_.emplace(w.id, want);
  }
}

void StreamSession::FollowCamera(const CameraMessage& message) {
  auto planet = generator::Planet::Create(planet_.params);
  if (!planet.ok()) return;  // validated when the stream opened
  proto::Camera camera;
  camera.position = message.position;
  camera.forward = message.forward;
  camera.fov_y_radians = message.fov_y_degrees * 3.14159265358979323846 / 180;
  camera.viewport_height_px = message.viewport_height;
  proto::LodOptions options;
  options.tile_depth = message.depth;
  options.max_screen_error_px = message.max_screen_error;
  options.max_level = std::min(options.max_level, generator::Path::kMaxLevel - message.depth);
  // O(nodes x level) arithmetic on the bounds, ~1 ms: no generation, so on this strand.
  const std::vector<proto::SelectedNode> cut = proto::SelectCut(*planet, camera, options);

  const auto shape = std::make_tuple(message.depth, message.format, message.skirts);
  if (shape != camera_shape_) {
    camera_shape_ = shape;
    camera_sent_.clear();
  }
  std::unordered_set<uint64_t> selected;
  for (const proto::SelectedNode& node : cut) selected.insert(node.path.id());
  // Wants of the previous camera that this one does not select: cancelled.
  for (auto it = camera_wants_.begin(); it != camera_wants_.end();) {
    if (selected.count(it->first) == 0 || wants_.count(it->second) == 0) {
      if (selected.count(it->first) == 0) CancelId(it->second);
      it = camera_wants_.erase(it);
    } else {
      ++it;
    }
  }
  for (const proto::SelectedNode& node : cut) {
    const uint64_t key = node.path.id();
    if (camera_sent_.count(key) != 0) continue;  // the client has it
    // Visible tiles by their screen-space error; the coarse ones behind the horizon last.
    const double priority = node.visible ? node.sse : -1;
    if (auto it = camera_wants_.find(key); it != camera_wants_.end()) {
      Want& want = wants_.at(it->second);
      if (!want.generating) {
        queue_.erase(want.order);
        want.order.priority = priority;  // same seq: it keeps its place among equals
        queue_.emplace(want.order, it->second);
      }
      continue;
    }
    if (wants_.size() >= kMaxPendingWants) break;
    TileKey tile;
    tile.planet = planet_;
    tile.path = node.path;
    tile.depth = message.depth;
    tile.format = message.format;
    tile.skirts = message.skirts;
    const uint32_t id = next_camera_id_++;
    if (next_camera_id_ == 0) next_camera_id_ = proto::kServerChosenIdBase;
    Want want{tile, {priority, next_seq_++}, false};
    queue_.emplace(want.order, id);
    wants_.emplace(id, want);
    camera_wants_.emplace(key, id);
  }
}

void StreamSession::CancelId(uint32_t id) {
  auto it = wants_.find(id);
  if (it == wants_.end()) return;
  if (!it->second.generating) queue_.erase(it->second.order);
  wants_.erase(it);  // a generation in progress finishes (and is cached) but is not sent
  state_.metrics.StreamTileCancelled();
}

void StreamSession::Cancel(const CancelMessage& message) {
  if (message.all) {
    std::vector<uint32_t> ids;
    for (const auto& [id, want] : wants_) ids.push_back(id);
    for (uint32_t id : ids) CancelId(id);
    return;
  }
  for (uint32_t id : message.ids) CancelId(id);
  if (!message.paths.empty()) {
    std::vector<uint32_t> ids;
    for (const auto& [id, want] : wants_) {
      for (const Path& p : message.paths) {
        if (want.key.path == p) ids.push_back(id);
      }
    }
    for (uint32_t id : ids) CancelId(id);
  }
}

void StreamSession::Pump() {
  while (open_ && !queue_.empty() && generating_ < kMaxGenerating &&
         out_.size() + generating_ < kSendWindowFrames + kMaxGenerating &&
         queued_bytes_ < state_.config.stream_max_queued_bytes) {
    const auto first = queue_.begin();
    const uint32_t id = first->second;
    queue_.erase(first);
    Want& want = wants_.at(id);
    if (CachedTilePtr hit = state_.tiles.Lookup(want.key, false)) {
      OnTile(id, want.order.seq, {Status::Ok(), std::move(hit), true});
      continue;
    }
    want.generating = true;
    ++generating_;
    state_.tiles.GetTileAfterMiss(
        want.key, false, [self = shared_from_this(), id, seq = want.order.seq](TileResult result) {
          net::post(self->ws_.get_executor(),
                    [self, id, seq, result = std::move(result)]() mutable {
                      --self->generating_;
                      self->OnTile(id, seq, std::move(result));
                      self->Pump();
                    });
        });
  }
}

void StreamSession::OnTile(uint32_t id, uint64_t seq, TileResult result) {
  const auto it = wants_.find(id);
  if (it == wants_.end() || it->second.order.seq != seq || closing_) return;  // cancelled
  const TileKey key = it->second.key;
  wants_.erase(it);
  if (id >= proto::kServerChosenIdBase) {
    camera_wants_.erase(key.path.id());
    camera_sent_.insert(key.path.id());
  }
  if (!result.status.ok()) {
    Enqueue(TextFrame(StreamTileErrorText(id, result.status)));
    return;
  }
  Outgoing out;
  proto::StreamTileHeader header;
  header.id = id;
  header.byte_length = static_cast<uint32_t>(result.tile->bytes.size());
  header.format = key.format;
  header.depth = key.depth;
  header.skirts = key.skirts;
  header.path = key.path;
  out.header = proto::EncodeStreamTileHeader(header);
  out.tile = std::move(result.tile);
  Enqueue(std::move(out));
}

void StreamSession::Enqueue(Outgoing out) {
  if (closing_) return;
  queued_bytes_ += out.size();
  state_.metrics.AddStreamQueuedBytes(static_cast<int64_t>(out.size()));
  out_.push_back(std::move(out));
  DoWrite();
}

void StreamSession::DoWrite() {
  if (writing_ || out_.empty() || closing_) return;
  writing_ = true;
  const Outgoing& front = out_.front();
  ws_.binary(front.tile != nullptr);
  // A client that stops reading stalls the write once the socket buffers are full: dropped.
  const uint64_t epoch = ++write_epoch_;
  write_timer_.expires_after(state_.config.stream_write_timeout);
  write_timer_.async_wait([self = shared_from_this(), epoch](beast::error_code ec) {
    if (ec || epoch != self->write_epoch_ || !self->writing_) return;
    self->closing_ = true;
    beast::error_code ignored;
    beast::get_lowest_layer(self->ws_).socket().close(ignored);
  });
  auto done = [self = shared_from_this()](beast::error_code ec, size_t bytes) {
    self->OnWrite(ec, bytes);
  };
  if (front.tile) {
    const std::array<net::const_buffer, 2> buffers = {
        net::buffer(front.header.data(), front.header.size()),
        net::buffer(front.tile->bytes.data(), front.tile->bytes.size())};
    ws_.async_write(buffers, std::move(done));
  } else {
    ws_.async_write(net::buffer(front.text), std::move(done));
  }
}

void StreamSession::OnWrite(beast::error_code ec, size_t bytes) {
  writing_ = false;
  ++write_epoch_;
  write_timer_.cancel();
  const size_t size = out_.front().size();
  const bool tile = out_.front().tile != nullptr;
  out_.pop_front();
  queued_bytes_ -= size;
  state_.metrics.AddStreamQueuedBytes(-static_cast<int64_t>(size));
  if (ec) {
    closing_ = true;
    open_ = false;
    queue_.clear();
    out_.clear();
    state_.metrics.AddStreamQueuedBytes(-static_cast<int64_t>(queued_bytes_));
    queued_bytes_ = 0;
    return;
  }
  bytes_sent_ += bytes;
  if (tile) {
    ++tiles_sent_;
    state_.metrics.StreamTileSent();
  }
  DoWrite();
  Pump();
}

void StreamSession::CloseWith(websocket::close_code code, const char* reason) {
  if (closing_) return;
  closing_ = true;
  open_ = false;
  queue_.clear();
  ws_.async_close(websocket::close_reason(code, reason),
                  [self = shared_from_this()](beast::error_code) {});
}

void StreamSession::LogEnd() {
  // One log line per request: the upgrade, when its stream ends (101, bytes sent, duration).
  Reply reply;
  reply.message.result(http::status::switching_protocols);
  reply.route = "stream";
  reply.cache = "-";
  const int64_t micros = MicrosecondsSince(start_);
  state_.metrics.RequestFinished("stream", 101, static_cast<double>(micros) * 1e-6);
  state_.LogRequest(info_, reply, bytes_sent_, micros);
}

}  // namespace planet::server
