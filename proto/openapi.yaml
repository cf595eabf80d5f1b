openapi: 3.0.3
info:
  title: fractal-planet tile server (planet-server)
  version: "1"
  description: |
    Planets of Willemse & Hawick (2013) over HTTP/1.1: planet metadata, any node's subtree as a
    tile (glb, drc or fpt; proto/SPEC.md), node neighbours, health and Prometheus metrics.
    docs/api.md is the prose version of this document and has the details this format cannot
    express.

    **Canonical URLs.** Every resource has one canonical URL: the seed without leading zeros,
    query parameters in alphabetical order (depth, detail_level, detail_roughness, roughness,
    skirts, variance, water), defaults
    left out except a tile's depth (always spelled, so `urls.tile` filled in is canonical), numbers in their shortest exact decimal form with a `.` or an exponent (`0.5`,
    `1.0`, `1e-04`), no empty query. A valid request spelled otherwise gets a `301` to the
    canonical target (the `Location` is an absolute path).

    **Caching.** Tiles, planet metadata, neighbours and redirects are
    `Cache-Control: public, max-age=31536000, immutable`; tiles have a strong ETag and answer
    `If-None-Match` with `304` without generating. `/healthz`, `/metrics` and errors are
    `no-store`.

    **CORS.** Every answer carries `Access-Control-Allow-Origin` (default `*`) and
    `Access-Control-Expose-Headers`; `OPTIONS` on any target is a preflight (`204`).

    **Compression.** gzip when `Accept-Encoding` allows it: JSON and metrics above 256 bytes,
    fpt tiles when their gzip saves at least 1 % (made lazily: the first request accepting gzip
    gets the identity bytes; the gzip representation has its own ETag, `"…-gzip"`); never glb or drc (Draco-compressed). `Vary:
    Accept-Encoding` on every answer that has or may have a gzip variant.

    **Errors** are JSON `{"error": {"code", "message"}}`; a full generation queue is `503` with
    `Retry-After: 1`. Connection-level errors (`400 bad_request`, `413 body_not_allowed`,
    `414 uri_too_long`, `431 headers_too_large`, `503` for too many connections) may answer any
    operation and close the connection.
servers:
  - url: http://127.0.0.1:8080
    description: planet-server defaults (--address 127.0.0.1 --port 8080)
# A public, read-only API: no authentication.
security: []
tags:
  - name: planets
    description: Planet metadata and node neighbours.
  - name: tiles
    description: Subtrees of nodes in the glb, drc and fpt wire formats.
  - name: operations
    description: Health, metrics, CORS preflight and the viewer's static files.
  - name: queries
    description: Heights, rays and the lattice of cells (docs/api.md §20).

paths:
  /v1/planets/{seed}:
    parameters:
      - $ref: "#/components/parameters/Seed"
      - $ref: "#/components/parameters/DetailLevel"
      - $ref: "#/components/parameters/DetailRoughness"
      - $ref: "#/components/parameters/Roughness"
      - $ref: "#/components/parameters/Variance"
      - $ref: "#/components/parameters/Water"
    get:
      tags: [planets]
      operationId: getPlanet
      summary: Planet metadata
      description: |
        The planet's key, its sea level and height range (measured on the whole planet at leaf
        level 9, on the generation pool, the first time), tile depth limits, format versions and
        URL templates.
      responses:
        "200":
          description: The planet's metadata.
          headers:
            Cache-Control: {$ref: "#/components/headers/CacheControlImmutable"}
            Vary: {$ref: "#/components/headers/VaryAcceptEncoding"}
            Content-Encoding: {$ref: "#/components/headers/ContentEncodingGzip"}
            Access-Control-Allow-Origin: {$ref: "#/components/headers/AccessControlAllowOrigin"}
            Access-Control-Expose-Headers: {$ref: "#/components/headers/AccessControlExposeHeaders"}
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Planet"}
              example:
                seed: 0
                roughness: 0.65
                variance: 0.1
                detail_level: 0
                water_fraction: 0.71113
                sea_level: 0.002960769591787379
                min_height: -0.04620813727704629
                max_height: 0.03930622651950634
                heights_measured_at_level: 9
                max_level: 30
                tile_depth: {default: 6, max: 8}
                formats: [glb, drc, fpt]
                format_versions: {glb: 1, drc: 1, fpt: 1}
                generation_version: 1
                root_path: root
                urls:
                  planet: /v1/planets/0
                  tile: /v1/planets/0/tiles/{path}.{format}?depth={depth}
                  tile_with_skirts: /v1/planets/0/tiles/{path}.{format}?depth={depth}&skirts=1
                  neighbors: /v1/planets/0/neighbors/{path}
                  tileset: /v1/planets/0/tileset.json
        "301": {$ref: "#/components/responses/Redirect"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "404": {$ref: "#/components/responses/NotFound"}
        "503": {$ref: "#/components/responses/Unavailable"}
    head:
      tags: [planets]
      operationId: headPlanet
      summary: Planet metadata, headers only
      responses:
        "200": {description: "As GET, without a body."}
        "301": {$ref: "#/components/responses/RedirectHead"}
        "400": {description: "As GET, without a body."}
        "503": {description: "As GET, without a body."}
    options:
      operationId: optionsPlanet
      tags: [operations]
      summary: CORS preflight (any target)
      responses:
        "204":
          description: Preflight answer; the target is not validated.
          headers:
            Access-Control-Allow-Methods:
              schema: {type: string, enum: ["GET, HEAD, POST, OPTIONS"]}
            Access-Control-Allow-Headers:
              description: The request's Access-Control-Request-Headers, echoed (if below 512 bytes).
              schema: {type: string}
            Access-Control-Max-Age:
              schema: {type: integer, enum: [86400]}
            Allow:
              schema: {type: string, enum: ["GET, HEAD, OPTIONS"]}
        "400": {$ref: "#/components/responses/BadRequest"}

  /v1/planets/{seed}/tiles/{path}.{format}:
    parameters:
      - $ref: "#/components/parameters/Seed"
      - name: path
        in: path
        required: true
        description: |
          The node's path, 1–30 of the letters L, T, C, R, or `root` for the whole planet.
        schema:
          type: string
          pattern: "^(root|[LTCR]{1,30})$"
        examples:
          root: {value: root}
          node: {value: CCLLL}
      - name: format
        in: path
        required: true
        description: |
          The wire format (proto/SPEC.md); it decides the Content-Type. glb and drc (Draco)
          carry float32 grid values: a tile of leaf level l = level(path) + depth exists in them
          only if each vertex coordinate lies within 2^(14 - l) planet radii (2^22 position steps)
          of the tile's grid origin, and each height within as much of its height offset; beyond,
          400 `out_of_range` ("tile too large for exact float32 grid values"), which happens at
          deep leaf levels of rough planets (roughness and variance near 1). fpt has no such
          limit: every valid tile URL is served.
        schema: {type: string, enum: [glb, drc, fpt]}
      - name: depth
        in: query
        required: false
        description: |
          Levels below the node: the tile holds 4^depth leaf triangles. Also level(path) + depth
          ≤ 30, and `root` needs depth ≥ 1. Canonical: always given; without it, a 301 to
          `depth=6`.
        schema: {type: integer, minimum: 0, maximum: 8, default: 6}
      - $ref: "#/components/parameters/DetailLevel"
      - $ref: "#/components/parameters/DetailRoughness"
      - $ref: "#/components/parameters/Roughness"
      - name: skirts
        in: query
        required: false
        description: |
          `1`: add skirt vertices and triangles along the tile's border (proto/SPEC.md
          "Skirts"). Not allowed with `root`. Canonical: omitted when 0.
        schema: {type: integer, enum: [0, 1], default: 0}
      - $ref: "#/components/parameters/Variance"
      - $ref: "#/components/parameters/Water"
      - $ref: "#/components/parameters/TilesetVersion"
      - name: If-None-Match
        in: header
        required: false
        description: A list of ETags (`W/` entries compare weakly) or `*`; a match answers 304.
        schema: {type: string}
      - name: Accept-Encoding
        in: header
        required: false
        description: "`gzip` (q > 0) or `*`: fpt tiles may be sent gzipped."
        schema: {type: string}
    get:
      tags: [tiles]
      operationId: getTile
      summary: A tile, the subtree of a node
      description: |
        The subtree of `path` at `depth`, in the chosen format (proto/SPEC.md). A cold tile is
        generated once on the generation pool; concurrent requests for it share that generation.
        The tile facts are also sent as response headers (all formats).
      responses:
        "200":
          description: The tile.
          headers:
            ETag: {$ref: "#/components/headers/ETag"}
            Cache-Control: {$ref: "#/components/headers/CacheControlImmutable"}
            X-Planet-Path: {$ref: "#/components/headers/XPlanetPath"}
            X-Planet-Depth: {$ref: "#/components/headers/XPlanetDepth"}
            X-Planet-Bounding-Sphere: {$ref: "#/components/headers/XPlanetBoundingSphere"}
            X-Planet-Height-Range: {$ref: "#/components/headers/XPlanetHeightRange"}
            X-Planet-Geometric-Error: {$ref: "#/components/headers/XPlanetGeometricError"}
            X-Planet-Position-Step: {$ref: "#/components/headers/XPlanetPositionStep"}
            X-Planet-Format-Version: {$ref: "#/components/headers/XPlanetFormatVersion"}
            Vary:
              description: "`Accept-Encoding`, on fpt tiles only."
              schema: {type: string}
            Content-Encoding:
              description: "`gzip`, on fpt tiles only, when asked for and smaller."
              schema: {type: string, enum: [gzip]}
            Access-Control-Allow-Origin: {$ref: "#/components/headers/AccessControlAllowOrigin"}
            Access-Control-Expose-Headers: {$ref: "#/components/headers/AccessControlExposeHeaders"}
          content:
            model/gltf-binary:
              schema: {type: string, format: binary}
            application/vnd.google.draco:
              schema: {type: string, format: binary}
            application/vnd.fractal-planet.fpt:
              schema: {type: string, format: binary}
        "301": {$ref: "#/components/responses/Redirect"}
        "304":
          description: |
            Not modified (If-None-Match matched); no body, no Content-Type or Content-Length,
            nothing generated.
          headers:
            ETag: {$ref: "#/components/headers/ETag"}
            Cache-Control: {$ref: "#/components/headers/CacheControlImmutable"}
            Vary:
              description: "`Accept-Encoding`, on fpt tiles only."
              schema: {type: string}
        "400": {$ref: "#/components/responses/BadRequest"}
        "404": {$ref: "#/components/responses/NotFound"}
        "500": {$ref: "#/components/responses/Internal"}
        "503": {$ref: "#/components/responses/Unavailable"}
    head:
      tags: [tiles]
      operationId: headTile
      summary: A tile's headers (facts, ETag, length) without the body
      description: Generates the tile if it is cold, like GET.
      responses:
        "200": {description: "As GET, without a body; Content-Length is the body GET would send."}
        "301": {$ref: "#/components/responses/RedirectHead"}
        "304": {description: "As GET."}
        "400": {description: "As GET, without a body."}
        "503": {description: "As GET, without a body."}
    options:
      operationId: optionsTile
      tags: [operations]
      summary: CORS preflight (any target)
      responses:
        "204":
          description: Preflight answer; the target is not validated.
          headers:
            Access-Control-Allow-Methods:
              schema: {type: string, enum: ["GET, HEAD, POST, OPTIONS"]}
            Access-Control-Allow-Headers:
              description: The request's Access-Control-Request-Headers, echoed (if below 512 bytes).
              schema: {type: string}
            Access-Control-Max-Age:
              schema: {type: integer, enum: [86400]}
            Allow:
              schema: {type: string, enum: ["GET, HEAD, OPTIONS"]}
        "400": {$ref: "#/components/responses/BadRequest"}

  /v1/planets/{seed}/neighbors/{path}:
    parameters:
      - $ref: "#/components/parameters/Seed"
      - name: path
        in: path
        required: true
        description: A node's path, 1–30 of the letters L, T, C, R (`root` has no neighbours).
        schema: {type: string, pattern: "^[LTCR]{1,30}$"}
        example: CCLLL
    get:
      tags: [planets]
      operationId: getNeighbors
      summary: The three neighbours of a node
      description: The nodes across its bottom, left and right edges. Takes no query parameters.
      responses:
        "200":
          description: The neighbours.
          headers:
            Cache-Control: {$ref: "#/components/headers/CacheControlImmutable"}
            Vary: {$ref: "#/components/headers/VaryAcceptEncoding"}
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Neighbors"}
              example: {path: CCLLL, bottom: CTRRR, left: CRTTT, right: CCLLC}
        "301": {$ref: "#/components/responses/Redirect"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "404": {$ref: "#/components/responses/NotFound"}
    head:
      tags: [planets]
      operationId: headNeighbors
      summary: Neighbours, headers only
      responses:
        "200": {description: "As GET, without a body."}
        "301": {$ref: "#/components/responses/RedirectHead"}
        "400": {description: "As GET, without a body."}
    options:
      operationId: optionsNeighbors
      tags: [operations]
      summary: CORS preflight (any target)
      responses:
        "204":
          description: Preflight answer; the target is not validated.
          headers:
            Access-Control-Allow-Methods:
              schema: {type: string, enum: ["GET, HEAD, POST, OPTIONS"]}
            Access-Control-Allow-Headers:
              description: The request's Access-Control-Request-Headers, echoed (if below 512 bytes).
              schema: {type: string}
            Access-Control-Max-Age:
              schema: {type: integer, enum: [86400]}
            Allow:
              schema: {type: string, enum: ["GET, HEAD, OPTIONS"]}
        "400": {$ref: "#/components/responses/BadRequest"}

  /v1/planets/{seed}/height:
    parameters:
      - $ref: "#/components/parameters/Seed"
      - $ref: "#/components/parameters/Dir"
      - $ref: "#/components/parameters/QueryLevel"
      - $ref: "#/components/parameters/Roughness"
      - $ref: "#/components/parameters/Variance"
      - $ref: "#/components/parameters/Water"
    get:
      tags: [queries]
      operationId: getHeight
      summary: Where the ray from the centre along dir meets the mesh of leaf level L
      description: |
        The leaf the ray meets (docs/api.md §20), the point on its flat triangle, its height
        (|point| - 1) and face normal: what intersecting the mesh of any tile holding the leaf
        gives, bit for bit. Never redirected; immutable.
      responses:
        "200":
          description: The surface point.
          headers:
            Cache-Control: {$ref: "#/components/headers/CacheControlImmutable"}
          content:
            application/json:
              schema: {$ref: "#/components/schemas/SurfacePoint"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "503": {$ref: "#/components/responses/Unavailable"}
    head:
      tags: [queries]
      operationId: headHeight
      summary: Height, headers only
      responses:
        "200": {description: "As GET, without a body."}
        "400": {description: "As GET, without a body."}
  /v1/planets/{seed}/heights:
    parameters:
      - $ref: "#/components/parameters/Seed"
      - $ref: "#/components/parameters/Roughness"
      - $ref: "#/components/parameters/Variance"
      - $ref: "#/components/parameters/Water"
    post:
      tags: [queries]
      operationId: postHeights
      summary: The heights of up to 10,000 directions at one leaf level
      requestBody:
        required: true
        content:
          application/json:
            schema:
              type: object
              required: [level, dirs]
              properties:
                level: {type: integer, minimum: 1, maximum: 30}
                dirs:
                  type: array
                  maxItems: 10000
                  items: {$ref: "#/components/schemas/Vector"}
            example: {level: 20, dirs: [[1, 0, 0], [0, 0, 1]]}
      responses:
        "200":
          description: The heights, in the order of dirs.
          headers:
            Cache-Control: {$ref: "#/components/headers/CacheControlNoStore"}
          content:
            application/json:
              schema:
                type: object
                required: [heights]
                properties:
                  heights: {type: array, items: {type: number}}
        "400": {$ref: "#/components/responses/BadRequest"}
        "405": {$ref: "#/components/responses/MethodNotAllowed"}
        "413":
          description: More than 10,000 directions (payload_too_large) or a body over 1 MiB.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Error"}
        "503": {$ref: "#/components/responses/Unavailable"}
  /v1/planets/{seed}/raycast:
    parameters:
      - $ref: "#/components/parameters/Seed"
      - name: origin
        in: query
        required: true
        description: The ray's origin, x,y,z in planet radii.
        schema: {type: string}
        example: "0,0,3"
      - $ref: "#/components/parameters/Dir"
      - $ref: "#/components/parameters/QueryLevel"
      - name: max_distance
        in: query
        required: false
        description: The longest hit distance, planet radii (default unbounded).
        schema: {type: number, minimum: 0}
      - $ref: "#/components/parameters/Roughness"
      - $ref: "#/components/parameters/Variance"
      - $ref: "#/components/parameters/Water"
    get:
      tags: [queries]
      operationId: getRaycast
      summary: The first point where a ray meets the mesh of leaf level L, or null
      responses:
        "200":
          description: The hit, or {"hit":null}.
          headers:
            Cache-Control: {$ref: "#/components/headers/CacheControlImmutable"}
          content:
            application/json:
              schema:
                type: object
                required: [hit]
                properties:
                  hit:
                    nullable: true
                    allOf: [{$ref: "#/components/schemas/RayHit"}]
        "400": {$ref: "#/components/responses/BadRequest"}
        "503": {$ref: "#/components/responses/Unavailable"}
  /v1/planets/{seed}/lattice.{format}:
    parameters:
      - $ref: "#/components/parameters/Seed"
      - name: format
        in: path
        required: true
        schema: {type: string, enum: [json, bin]}
      - name: level
        in: query
        required: true
        description: The lattice's leaf level, 1-8.
        schema: {type: integer, minimum: 1, maximum: 8}
      - $ref: "#/components/parameters/Roughness"
      - $ref: "#/components/parameters/Variance"
      - $ref: "#/components/parameters/Water"
    get:
      tags: [queries]
      operationId: getLattice
      summary: The cells of leaf level L with their neighbours (proto/spec/lattice.md)
      responses:
        "200":
          description: The lattice, JSON (gzip when accepted) or the binary of proto/spec/lattice.md.
          headers:
            Cache-Control: {$ref: "#/components/headers/CacheControlImmutable"}
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Lattice"}
            application/octet-stream:
              schema: {type: string, format: binary}
        "400": {$ref: "#/components/responses/BadRequest"}
        "503": {$ref: "#/components/responses/Unavailable"}

  /v1/planets/{seed}/tileset.json:
    parameters:
      - $ref: "#/components/parameters/Seed"
      - $ref: "#/components/parameters/DetailLevel"
      - $ref: "#/components/parameters/DetailRoughness"
      - $ref: "#/components/parameters/Roughness"
      - $ref: "#/components/parameters/Variance"
      - $ref: "#/components/parameters/Water"
      - name: radius
        in: query
        required: false
        description: |
          The planet's radius in metres: the root transform's scale. 0 < M ≤ 1e12; default
          Earth's mean radius, 6371000, canonically omitted; canonically spelled like the other
          numbers (`1000.0`).
        schema: {type: number, format: double, exclusiveMinimum: true, minimum: 0, maximum: 1.0e12, default: 6371000}
      - $ref: "#/components/parameters/TilesetVersion"
    get:
      tags: [planets]
      operationId: getTileset
      summary: The planet as a 3D Tiles 1.1 tileset (entry file)
      description: |
        docs/api.md §21. The quad-tree's nodes of levels 0–3 as tiles with glb content (REPLACE
        refinement) and the 256 nodes of level 4 as links to their external tileset files;
        relative URIs; bounding spheres in the z-up tile frame and geometric errors in planet
        radii (the glb content's units), which the root transform (scale `radius`) turns into
        metres, as CesiumJS applies it.
      responses:
        "200":
          description: The tileset JSON.
          headers:
            ETag: {$ref: "#/components/headers/TilesetETag"}
            Cache-Control: {$ref: "#/components/headers/CacheControlImmutable"}
            Vary: {$ref: "#/components/headers/VaryAcceptEncoding"}
            Content-Encoding: {$ref: "#/components/headers/ContentEncodingGzip"}
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Tileset"}
        "304":
          description: Not modified (If-None-Match named one of the tileset's ETags).
          headers:
            ETag: {$ref: "#/components/headers/TilesetETag"}
            Cache-Control: {$ref: "#/components/headers/CacheControlImmutable"}
        "301": {$ref: "#/components/responses/Redirect"}
        "400": {$ref: "#/components/responses/BadRequest"}
    head:
      tags: [planets]
      operationId: headTileset
      summary: Tileset, headers only
      responses:
        "200": {description: "As GET, without a body."}
        "301": {$ref: "#/components/responses/RedirectHead"}
        "400": {description: "As GET, without a body."}

  /v1/planets/{seed}/tilesets/{path}.json:
    parameters:
      - $ref: "#/components/parameters/Seed"
      - name: path
        in: path
        required: true
        description: A node of level 4, 8, 12, 16, 20 or 24 (other levels are a 404).
        schema: {type: string, pattern: "^([LTCR]{4}){1,6}$"}
        example: CCTT
      - $ref: "#/components/parameters/DetailLevel"
      - $ref: "#/components/parameters/DetailRoughness"
      - $ref: "#/components/parameters/Roughness"
      - $ref: "#/components/parameters/Variance"
      - $ref: "#/components/parameters/Water"
      - $ref: "#/components/parameters/TilesetVersion"
    get:
      tags: [planets]
      operationId: getTilesetFile
      summary: An external tileset file of the planet's tileset
      description: |
        The node and the three levels below it with glb content, and the nodes four levels down as
        links to their own files; URIs relative to this file (`../tiles/…`); no transform (it is
        inherited from tileset.json).
      responses:
        "200":
          description: The tileset JSON.
          headers:
            ETag: {$ref: "#/components/headers/TilesetETag"}
            Cache-Control: {$ref: "#/components/headers/CacheControlImmutable"}
            Vary: {$ref: "#/components/headers/VaryAcceptEncoding"}
            Content-Encoding: {$ref: "#/components/headers/ContentEncodingGzip"}
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Tileset"}
        "304":
          description: Not modified.
          headers:
            ETag: {$ref: "#/components/headers/TilesetETag"}
        "301": {$ref: "#/components/responses/Redirect"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "404": {$ref: "#/components/responses/NotFound"}
    head:
      tags: [planets]
      operationId: headTilesetFile
      summary: Tileset file, headers only
      responses:
        "200": {description: "As GET, without a body."}
        "301": {$ref: "#/components/responses/RedirectHead"}
        "400": {description: "As GET, without a body."}
        "404": {description: "As GET, without a body."}

  /healthz:
    get:
      tags: [operations]
      operationId: getHealth
      summary: Liveness
      description: Answered by the I/O thread; does not wait for the generation pool. No parameters.
      responses:
        "200":
          description: The server runs.
          headers:
            Cache-Control: {$ref: "#/components/headers/CacheControlNoStore"}
          content:
            application/json:
              schema:
                type: object
                required: [status]
                properties:
                  status: {type: string, enum: [ok]}
        "301": {$ref: "#/components/responses/Redirect"}
        "400": {$ref: "#/components/responses/BadRequest"}
    head:
      tags: [operations]
      operationId: headHealth
      summary: Liveness, headers only
      responses:
        "200": {description: The server runs.}
        "400": {description: "As GET, without a body."}

  /metrics:
    get:
      tags: [operations]
      operationId: getMetrics
      summary: Prometheus metrics
      description: |
        Text exposition format 0.0.4: planet_http_requests_total{route,status},
        planet_http_request_duration_seconds{route} (histogram), planet_http_in_flight_requests,
        planet_cache_hits_total, planet_cache_misses_total, planet_cache_evictions_total,
        planet_cache_bytes, planet_cache_entries, planet_generations_total,
        planet_generation_queue_length. No parameters.
      responses:
        "200":
          description: The metrics.
          headers:
            Cache-Control: {$ref: "#/components/headers/CacheControlNoStore"}
            Vary: {$ref: "#/components/headers/VaryAcceptEncoding"}
            Content-Encoding: {$ref: "#/components/headers/ContentEncodingGzip"}
          content:
            text/plain; version=0.0.4:
              schema: {type: string}
              example: |
                # HELP planet_generations_total Subtrees generated and encoded.
                # TYPE planet_generations_total counter
                planet_generations_total 10
        "301": {$ref: "#/components/responses/Redirect"}
        "400": {$ref: "#/components/responses/BadRequest"}

  /:
    get:
      tags: [operations]
      operationId: getIndex
      summary: The viewer (static files under --web-root)
      description: |
        Every target outside /v1/, /healthz and /metrics is a static file of the viewer under
        `--web-root` (`/` and paths ending in `/` serve index.html). Without a web root, `/` is a
        small HTML page that links to the API and other files are 404.
      responses:
        "200":
          description: The file.
          headers:
            Cache-Control:
              description: "`no-cache` for .html, `public, max-age=3600` otherwise."
              schema: {type: string}
          content:
            text/html; charset=utf-8:
              schema: {type: string}
        "400": {$ref: "#/components/responses/BadRequest"}
        "404": {$ref: "#/components/responses/NotFound"}

components:
  parameters:
    Dir:
      name: dir
      in: query
      required: true
      description: A direction x,y,z (any length, not zero, finite; commas may be %2C).
      schema: {type: string}
      example: "0.3,-0.5,0.8"
    QueryLevel:
      name: level
      in: query
      required: true
      description: The leaf (path) level of the mesh, 1-30.
      schema: {type: integer, minimum: 1, maximum: 30}
    Seed:
      name: seed
      in: path
      required: true
      description: |
        Decimal integer 0 … 18446744073709551615 (2^64 − 1), digits only. Leading zeros
        redirect.
      schema: {type: string, pattern: "^[0-9]{1,20}$"}
      example: "0"
    Roughness:
      name: roughness
      in: query
      required: false
      description: |
        R: the displacement range shrinks by R per level; 0 < R ≤ 1. Default: the paper's
        Fig. 9 (0.65), canonically omitted.
      schema: {type: number, format: double, exclusiveMinimum: true, minimum: 0, maximum: 1, default: 0.65}
    DetailLevel:
      name: detail_level
      in: query
      required: false
      description: |
        L_d: the path level from which the fine-scale schedule applies (docs/generation.md §5);
        0 … 30, 0 = off (the paper's planet, bit for bit). Default 0, canonically omitted.
      schema: {type: integer, minimum: 0, maximum: 30, default: 0}
    DetailRoughness:
      name: detail_roughness
      in: query
      required: false
      description: |
        R_f: the displacement range shrinks by R_f per level above detail_level; 0 < R_f ≤ 1.
        Only with detail_level ≥ 1 (else a 400). Default 0.4, canonically omitted.
      schema: {type: number, format: double, exclusiveMinimum: true, minimum: 0, maximum: 1, default: 0.4}
    Variance:
      name: variance
      in: query
      required: false
      description: V, the displacement range of the root; 0 < V ≤ 1. Default 0.1, canonically omitted.
      schema: {type: number, format: double, exclusiveMinimum: true, minimum: 0, maximum: 1, default: 0.1}
    Water:
      name: water
      in: query
      required: false
      description: The water fraction by area, which fixes the sea level; 0 ≤ W ≤ 1. Default 0.71113, canonically omitted.
      schema: {type: number, format: double, minimum: 0, maximum: 1, default: 0.71113}
    TilesetVersion:
      name: v
      in: query
      required: false
      description: |
        The tileset version, the tileset's asset.tilesetVersion, which CesiumJS appends to every
        URI it derives from a tileset file (docs/api.md §21). It does not change the resource;
        canonically the query's last parameter. Any other value is a 404.
      schema: {type: string, enum: [tileset1-generation1-glb1]}

  headers:
    ETag:
      description: Strong; a 64-bit hash of the canonical URL and the format and generation versions.
      schema: {type: string, pattern: "^\"[0-9a-f]{16}\"$"}
      example: "\"8e0a8445071496f9\""
    TilesetETag:
      description: Strong; a hash of the canonical URL and the tileset and generation versions; `-gzip` before the closing quote for the gzip representation.
      schema: {type: string, pattern: "^\"[0-9a-f]{16}(-gzip)?\"$"}
    CacheControlImmutable:
      schema: {type: string, enum: ["public, max-age=31536000, immutable"]}
    CacheControlNoStore:
      schema: {type: string, enum: [no-store]}
    VaryAcceptEncoding:
      schema: {type: string, example: Accept-Encoding}
    ContentEncodingGzip:
      description: Present when the body is gzipped.
      schema: {type: string, enum: [gzip]}
    AccessControlAllowOrigin:
      description: The configured origin (--cors-origin, default `*`); absent when CORS is off.
      schema: {type: string, example: "*"}
    AccessControlExposeHeaders:
      description: >-
        `*` (every header) with the default origin `*`, which admits no credentials; with a
        named `--cors-origin`, the list of ETag and the X-Planet-* headers.
      schema:
        type: string
        example: '*'
    XPlanetPath:
      description: The node's path; `root` for the whole planet.
      schema: {type: string, example: CCLLL}
    XPlanetDepth:
      schema: {type: integer, minimum: 0, maximum: 8}
    XPlanetBoundingSphere:
      description: "`x,y,z,r`: bounding sphere of every vertex (skirts included), planet radii."
      schema: {type: string, example: "0.6469092825937379,0.3721713543908239,-0.6420761417178609,0.15038093603050143"}
    XPlanetHeightRange:
      description: "`min,max` height of the tile's own vertices."
      schema: {type: string, example: "0.015107878995882267,0.02452148489867936"}
    XPlanetGeometricError:
      description: Upper bound on the distance to the full-resolution surface, planet radii.
      schema: {type: string, example: "0.0012516656425029813"}
    XPlanetPositionStep:
      description: The quantisation step 2^-(level + 8), planet radii.
      schema: {type: string, example: "1.9073486328125e-06"}
    XPlanetFormatVersion:
      description: The version of the tile's format (format_versions in the planet metadata).
      schema: {type: integer, minimum: 1, example: 1}
    RetryAfter:
      schema: {type: integer, enum: [1]}
    Location:
      description: The canonical target, an absolute path.
      schema: {type: string, example: "/v1/planets/0/tiles/CC.glb?depth=4&water=0.5"}

  responses:
    Redirect:
      description: Moved permanently to the canonical URL of the same resource.
      headers:
        Location: {$ref: "#/components/headers/Location"}
        Cache-Control: {$ref: "#/components/headers/CacheControlImmutable"}
      content:
        application/json:
          schema:
            type: object
            required: [location]
            properties:
              location: {type: string}
          example: {location: "/v1/planets/0/tiles/CC.glb?depth=4&water=0.5"}
    RedirectHead:
      description: As the GET redirect, without a body.
      headers:
        Location: {$ref: "#/components/headers/Location"}
    BadRequest:
      description: |
        Invalid seed, path, format, parameter or number (`invalid_argument`); a value out of range,
        or a glb/drc tile beyond the float32 grid (`out_of_range`); a malformed HTTP request, a
        Transfer-Encoding not ending in chunked, an HTTP/1.1 request without exactly one Host
        (`bad_request`).
      headers:
        Cache-Control: {$ref: "#/components/headers/CacheControlNoStore"}
      content:
        application/json:
          schema: {$ref: "#/components/schemas/Error"}
          example: {error: {code: out_of_range, message: "depth must be between 0 and 8"}}
    MethodNotAllowed:
      description: The wrong method for the resource (heights takes POST only).
      headers:
        Allow:
          schema: {type: string}
      content:
        application/json:
          schema: {$ref: "#/components/schemas/Error"}
    NotFound:
      description: No such resource under /v1/, or no such static file.
      headers:
        Cache-Control: {$ref: "#/components/headers/CacheControlNoStore"}
      content:
        application/json:
          schema: {$ref: "#/components/schemas/Error"}
          example: {error: {code: not_found, message: "no such resource; see /v1/planets/{seed}"}}
    Internal:
      description: A bug.
      content:
        application/json:
          schema: {$ref: "#/components/schemas/Error"}
    Unavailable:
      description: |
        The generation queue is full, memory ran out while generating, or every connection slot
        is busy with a request (waiting connections give up their slot to new ones). Retry after
        the given seconds.
      headers:
        Retry-After: {$ref: "#/components/headers/RetryAfter"}
        Cache-Control: {$ref: "#/components/headers/CacheControlNoStore"}
      content:
        application/json:
          schema: {$ref: "#/components/schemas/Error"}
          example: {error: {code: unavailable, message: "the server is busy generating tiles; retry shortly"}}

  schemas:
    Tileset:
      description: A 3D Tiles 1.1 tileset (its schema is the 3D Tiles specification's tileset.schema.json).
      type: object
      required: [asset, geometricError, root]
      properties:
        asset:
          type: object
          properties:
            version: {type: string, enum: ["1.1"]}
            tilesetVersion: {type: string, enum: [tileset1-generation1-glb1]}
        geometricError: {type: number, description: "In planet radii, the content's units; the root transform makes them metres."}
        root:
          type: object
          required: [boundingVolume, geometricError, refine]
          properties:
            transform: {type: array, items: {type: number}, minItems: 16, maxItems: 16}
            boundingVolume:
              type: object
              properties:
                sphere: {type: array, items: {type: number}, minItems: 4, maxItems: 4}
            geometricError: {type: number}
            refine: {type: string, enum: [REPLACE]}
            content:
              type: object
              properties:
                uri: {type: string, example: "tiles/root.glb?depth=6"}
            children: {type: array, items: {type: object}}
    Vector:
      type: array
      minItems: 3
      maxItems: 3
      items: {type: number}
    SurfacePoint:
      type: object
      required: [height, point, normal, path]
      properties:
        height: {type: number}
        point: {$ref: "#/components/schemas/Vector"}
        normal: {$ref: "#/components/schemas/Vector"}
        path: {type: string, pattern: "^[LTCR]{1,30}$"}
    RayHit:
      type: object
      required: [point, distance, height, normal, path]
      properties:
        point: {$ref: "#/components/schemas/Vector"}
        distance: {type: number}
        height: {type: number}
        normal: {$ref: "#/components/schemas/Vector"}
        path: {type: string, pattern: "^[LTCR]{1,30}$"}
    Lattice:
      type: object
      required: [format, version, seed, roughness, variance, level, vertex_count, positions, heights, neighbors]
      properties:
        format: {type: string, enum: [planet-lattice]}
        version: {type: integer, enum: [1]}
        seed: {type: integer}
        roughness: {type: number}
        variance: {type: number}
        level: {type: integer}
        vertex_count: {type: integer}
        positions: {type: array, items: {$ref: "#/components/schemas/Vector"}}
        heights: {type: array, items: {type: number}}
        neighbors:
          type: array
          items: {type: array, minItems: 3, maxItems: 6, items: {type: integer}}
    Error:
      type: object
      required: [error]
      properties:
        error:
          type: object
          required: [code, message]
          properties:
            code:
              type: string
              description: Stable, machine-readable.
              enum:
                - invalid_argument
                - out_of_range
                - bad_request
                - not_found
                - method_not_allowed
                - body_not_allowed
                - uri_too_long
                - headers_too_large
                - unavailable
                - internal
            message:
              type: string
              description: For people; never repeats the request's input; may change.
    Planet:
      type: object
      required: [seed, roughness, variance, water_fraction, sea_level, min_height, max_height,
                 heights_measured_at_level, max_level, tile_depth, formats, format_versions,
                 generation_version, root_path, urls]
      properties:
        seed:
          type: integer
          format: int64
          minimum: 0
          description: Up to 2^64 − 1 (an unsigned 64-bit integer in the JSON text).
        roughness: {type: number, format: double}
        variance: {type: number, format: double}
        detail_level: {type: integer, minimum: 0, maximum: 30, description: "L_d; 0 = off (absent from servers before the fine-scale schedule)"}
        detail_roughness: {type: number, format: double, description: "R_f; present only when detail_level ≥ 1"}
        water_fraction: {type: number, format: double}
        sea_level:
          type: number
          format: double
          description: The height (radius − 1) below which the fraction water_fraction of the area lies.
        min_height: {type: number, format: double}
        max_height: {type: number, format: double}
        heights_measured_at_level: {type: integer, enum: [9]}
        max_level: {type: integer, enum: [30]}
        tile_depth:
          type: object
          required: [default, max]
          properties:
            default: {type: integer, enum: [6]}
            max: {type: integer, enum: [8]}
        formats:
          type: array
          items: {type: string, enum: [glb, drc, fpt]}
        format_versions:
          type: object
          required: [glb, drc, fpt]
          properties:
            glb: {type: integer}
            drc: {type: integer}
            fpt: {type: integer}
        generation_version: {type: integer}
        root_path: {type: string, enum: [root]}
        grid_limit:
          type: object
          description: "glb and drc tiles exist only where every grid value fits in max_steps position steps of the tile's grid origin (else 400 out_of_range); fpt has no such limit."
          required: [formats, max_steps]
          properties:
            formats: {type: array, items: {type: string, enum: [glb, drc]}}
            max_steps: {type: integer, enum: [4194304]}
        urls:
          type: object
          required: [planet, tile, tile_with_skirts, neighbors, tileset]
          properties:
            planet: {type: string, description: This resource's canonical target.}
            tile: {type: string, description: "Template with {path}, {format}, {depth}; filled in, a canonical target."}
            tile_with_skirts: {type: string, description: "The same for tiles with skirts (not root)."}
            neighbors: {type: string, description: "Template with {path}."}
            tileset: {type: string, description: "The planet's 3D Tiles tileset (canonical target, no placeholders)."}
    Neighbors:
      type: object
      required: [path, bottom, left, right]
      properties:
        path: {type: string}
        bottom: {type: string}
        left: {type: string}
        right: {type: string}
