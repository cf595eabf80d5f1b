-- wrk script: every request asks for a different tile, so every request is a cold tile.
-- Request n of thread t (of T threads) is the level-LEVEL node whose base-4 digits (L=0, T=1,
-- C=2, R=3) spell START + t + n*T. Environment: FORMAT (glb), DEPTH (6), LEVEL (10), START (0).
--   wrk -t2 -c16 -d10s -s bench/server/cycle.lua http://127.0.0.1:PORT
local threads = {}
local counter = 0

function setup(thread)
  thread:set("id", #threads)
  table.insert(threads, thread)
end

function init(args)
  format = os.getenv("FORMAT") or "glb"
  depth = tonumber(os.getenv("DEPTH") or "6")
  level = tonumber(os.getenv("LEVEL") or "10")
  start = tonumber(os.getenv("START") or "0")
  nthreads = tonumber(os.getenv("WRK_THREADS") or "1")
  query = "?depth=" .. depth
end

local letters = { "L", "T", "C", "R" }

local function path_of(n)
  local out = {}
  for i = level, 1, -1 do
    out[i] = letters[(n % 4) + 1]
    n = math.floor(n / 4)
  end
  return table.concat(out)
end

function request()
  local n = start + id + counter * nthreads
  counter = counter + 1
  return wrk.format("GET", "/v1/planets/0/tiles/" .. path_of(n) .. "." .. format .. query)
end

function done(summary, latency, requests)
  io.stderr:write(string.format("cycle.lua: %d requests, %d non-2xx, %d socket errors\n",
    summary.requests, summary.errors.status,
    summary.errors.connect + summary.errors.read + summary.errors.write + summary.errors.timeout))
end
