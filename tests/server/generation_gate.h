// A gate that holds every tile generation of a server until opened, so that requests and wants
// pile up behind it; it counts the generations that reached it. Shared by the server and client
// tests.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <thread>

#include "planet/server/server.h"
#include "tile_service.h"

namespace planet::server::testing {

class GenerationGate {
 public:
  explicit GenerationGate(Server& server) : server_(server) {
    // The hook holds the shared state, not the gate: a worker can still be inside it (its copy
    // of the hook) after the gate is gone.
    server_.tiles().SetGenerationHookForTesting([state = state_](const TileKey&) {
      state->entered.fetch_add(1);
      for (int i = 0; i < 15000 && !state->open.load(); ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
    });
  }
  ~GenerationGate() { Open(); }
  GenerationGate(const GenerationGate&) = delete;
  GenerationGate& operator=(const GenerationGate&) = delete;

  // Lets every held and later generation through.
  void Open() {
    state_->open = true;
    server_.tiles().SetGenerationHookForTesting(nullptr);
  }
  // Waits until `n` generations have reached the gate; false on timeout.
  bool WaitEntered(int n, std::chrono::milliseconds timeout = std::chrono::milliseconds(20000)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (state_->entered.load() < n) {
      if (std::chrono::steady_clock::now() > deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return true;
  }

 private:
  struct State {
    std::atomic<bool> open{false};
    std::atomic<int> entered{0};
  };
  Server& server_;
  std::shared_ptr<State> state_ = std::make_shared<State>();
};

}  // namespace planet::server::testing
