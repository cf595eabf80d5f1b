# planet-server in a container: build and test exactly as the README does (scripts/install-deps.sh,
# scripts/build.sh through scripts/test.sh), then copy the server and the viewer's files into a
# slim runtime image.
#
#   docker build -t fractal-planet .
#   docker run --rm -p 8080:8080 fractal-planet        # http://127.0.0.1:8080/ (docs/api.md)
#
# Flags (planet-server --help) go after the image name, replacing the default command, e.g.
#   docker run --rm -p 8080:8080 fractal-planet planet-server --address 0.0.0.0 --workers 4

# ---- build and test ----------------------------------------------------------------------------
FROM debian:12 AS build
ARG DEBIAN_FRONTEND=noninteractive
WORKDIR /src

# Dependencies first (the install script and web/'s lock file), so this layer survives source edits.
COPY scripts/install-deps.sh scripts/
COPY web/package.json web/package-lock.json web/
RUN bash scripts/install-deps.sh

# Build (Release, into build/) and run every test, as CI does; install-deps.sh now finds web/'s
# sources and builds the viewer into web/dist (a web/dist from the build context is replaced).
# Debian's Node.js 18 builds the viewer (Vite 5); the viewer's end-to-end test needs Node.js 20
# (playwright-core) and reports itself skipped here: CI runs it.
COPY . .
RUN rm -rf web/dist web/test-results && bash scripts/test.sh

# ---- runtime ----------------------------------------------------------------------------------
FROM debian:12-slim
ARG DEBIAN_FRONTEND=noninteractive
# planet-server's shared libraries (ldd: libdraco, libspdlog, libfmt; zlib and libstdc++ are in
# the base image) and curl for the health check.
RUN apt-get update -q \
 && apt-get install -y -q --no-install-recommends libdraco7 libspdlog1.10 libfmt9 curl \
 && rm -rf /var/lib/apt/lists/*
RUN useradd --system --uid 10001 --user-group --no-create-home --home-dir /nonexistent \
      --shell /usr/sbin/nologin planet

COPY --from=build /src/build/bin/planet-server /usr/local/bin/planet-server
COPY --from=build /src/web/dist /srv/planet/web

USER planet:planet
EXPOSE 8080
HEALTHCHECK --interval=30s --timeout=3s --start-period=10s --retries=3 \
  CMD curl -fsS -o /dev/null http://127.0.0.1:8080/healthz || exit 1
# Listen on every interface of the container; serve the viewer when it is there. `exec` makes
# planet-server PID 1, so `docker stop` (SIGTERM) drains it gracefully.
CMD ["/bin/sh", "-c", "if [ -f /srv/planet/web/index.html ]; then exec planet-server --address 0.0.0.0 --port 8080 --web-root /srv/planet/web; else exec planet-server --address 0.0.0.0 --port 8080; fi"]
