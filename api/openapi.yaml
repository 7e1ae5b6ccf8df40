openapi: 3.1.0
info:
  title: pemrender
  version: 0.1.0
  summary: Headless rendering of glTF 2.0 scenes lit by HDR probes through partial environment maps.
  description: |
    Upload a probe (.hdr or .exr) and a scene (.glb, .gltf, or a .gltf with its files), then
    ask for renders by id. Ids are content hashes: the same bytes always get the same id.
    The built-in procedural sky and default scene have the id `default`.
    Every error is an RFC 9457 problem (`application/problem+json`). When the service runs
    with `--token-file`, every `/v1` route needs `Authorization: Bearer <token>`.
  license:
    name: MIT
    identifier: MIT
servers:
  - url: http://127.0.0.1:8080
security:
  - {}
  - bearer: []
tags:
  - name: probes
    description: HDR environment probes and the lights the median cut makes of them.
  - name: scenes
    description: glTF 2.0 scenes.
  - name: renders
    description: Images of a scene under a probe.
  - name: diff
    description: Image comparison, the gate `pemrender diff` and `pemrender check` use.
  - name: batch
    description: Many renders as one job, their images as one zip.
  - name: operations
    description: Health, readiness, metrics and the service's state.
  - name: page
    description: The page for people (docs/page.md), served from files embedded in the binary.
paths:
  /:
    get:
      tags: [page]
      operationId: getPage
      summary: The page for people; upload, render, compare.
      description: |
        Public even with `--token-file`: it holds no data, and sends the token a person
        types in with its calls to `/v1`. Strict Content-Security-Policy (its own files only).
      security: [{}]
      parameters:
        - $ref: '#/components/parameters/IfNoneMatch'
      responses:
        '200':
          description: The page.
          headers:
            ETag: {$ref: '#/components/headers/AssetETag'}
            Content-Security-Policy: {$ref: '#/components/headers/ContentSecurityPolicy'}
          content:
            text/html:
              schema: {type: string}
        '304':
          description: The copy named by If-None-Match is current.
          headers:
            ETag: {$ref: '#/components/headers/AssetETag'}
  /web/{file}:
    parameters:
      - name: file
        in: path
        required: true
        description: A file of the page (server/web/), e.g. `page.js`.
        schema: {type: string, pattern: '^[A-Za-z0-9_.-]+$'}
    get:
      tags: [page]
      operationId: getPageFile
      summary: The page's stylesheet, JavaScript modules and icon.
      security: [{}]
      parameters:
        - $ref: '#/components/parameters/IfNoneMatch'
      responses:
        '200':
          description: The file, typed by its extension.
          headers:
            ETag: {$ref: '#/components/headers/AssetETag'}
            Content-Security-Policy: {$ref: '#/components/headers/ContentSecurityPolicy'}
          content:
            text/javascript:
              schema: {type: string}
            text/css:
              schema: {type: string}
            image/svg+xml:
              schema: {type: string}
        '304':
          description: The copy named by If-None-Match is current.
          headers:
            ETag: {$ref: '#/components/headers/AssetETag'}
        '404': {$ref: '#/components/responses/NotFound'}
  /healthz:
    get:
      tags: [operations]
      operationId: getHealth
      summary: The process is alive.
      security: [{}]
      responses:
        '200':
          description: Alive.
          content:
            application/json:
              schema:
                type: object
                required: [status]
                properties:
                  status: {type: string, const: alive}
  /readyz:
    get:
      tags: [operations]
      operationId: getReadiness
      summary: The device is up (not being recreated after a loss) and a render would be queued.
      security: [{}]
      responses:
        '200':
          description: Ready.
          content:
            application/json:
              schema:
                type: object
                required: [status, device, queue_depth, queue_capacity]
                properties:
                  status: {type: string, const: ready}
                  device: {type: string}
                  queue_depth: {type: integer, minimum: 0}
                  queue_capacity: {type: integer, minimum: 1}
                  disk_cache:
                    description: >-
                      With --cache-dir: the PEM stack cache's disk tier. Failed writes (a full
                      disk) leave the service ready; renders go on without the disk.
                    type: object
                    required: [writes, write_failures, rejects]
                    properties:
                      writes: {type: integer, minimum: 0}
                      write_failures: {type: integer, minimum: 0}
                      rejects: {type: integer, minimum: 0, description: 'Files found truncated or corrupt: removed and rebuilt, never used.'}
                      last_error: {type: string}
        '503': {$ref: '#/components/responses/Unavailable'}
  /metrics:
    get:
      tags: [operations]
      operationId: getMetrics
      summary: Prometheus text exposition of requests, stage latencies, caches and the queue.
      security: [{}]
      responses:
        '200':
          description: The metrics.
          content:
            text/plain:
              schema: {type: string}
  /v1/status:
    get:
      tags: [operations]
      operationId: getStatus
      summary: The device, the render queue, the caches and the uploads held, as JSON.
      description: What `/metrics` samples (and the request limits), for a page or a script.
      responses:
        '200':
          description: The state now.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Status'}
        '401': {$ref: '#/components/responses/Unauthorized'}
  /v1/probes:
    post:
      tags: [probes]
      operationId: uploadProbe
      summary: Upload a probe.
      requestBody:
        required: true
        content:
          image/vnd.radiance:
            schema: {type: string, contentMediaType: image/vnd.radiance}
          image/x-exr:
            schema: {type: string, contentMediaType: image/x-exr}
          application/octet-stream:
            schema: {type: string, contentMediaType: application/octet-stream}
      responses:
        '200':
          description: These bytes were uploaded before; the same id.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Probe'}
        '201':
          description: Stored.
          headers:
            Location: {$ref: '#/components/headers/Location'}
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Probe'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
  /v1/probes/{id}:
    parameters:
      - $ref: '#/components/parameters/Id'
    get:
      tags: [probes]
      operationId: getProbe
      summary: A probe's figures and the light counts whose PEM stacks are cached.
      responses:
        '200':
          description: The probe.
          content:
            application/json:
              schema:
                allOf:
                  - $ref: '#/components/schemas/Probe'
                  - type: object
                    required: [cached_light_counts]
                    properties:
                      cached_light_counts:
                        type: array
                        items: {type: integer, minimum: 1}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
    delete:
      tags: [probes]
      operationId: deleteProbe
      summary: Forget a probe.
      responses:
        '204': {description: Deleted.}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '405': {$ref: '#/components/responses/MethodNotAllowed'}
  /v1/probes/{id}/lights:
    parameters:
      - $ref: '#/components/parameters/Id'
      - $ref: '#/components/parameters/Lights'
    get:
      tags: [probes]
      operationId: getProbeLights
      summary: The probe's median-cut lights (the JSON of `pemrender probe info --json --lights N`).
      responses:
        '200':
          description: The probe's figures and its lights.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/ProbeLights'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '413': {$ref: '#/components/responses/TooLarge'}
  /v1/probes/{id}/partition.png:
    parameters:
      - $ref: '#/components/parameters/Id'
      - $ref: '#/components/parameters/Lights'
    get:
      tags: [probes]
      operationId: getProbePartition
      summary: The probe tone-mapped, its regions outlined in red and the lights as green crosses.
      responses:
        '200':
          description: The picture.
          content:
            image/png:
              schema: {type: string, contentMediaType: image/png}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '413': {$ref: '#/components/responses/TooLarge'}
  /v1/scenes:
    post:
      tags: [scenes]
      operationId: uploadScene
      summary: Upload a scene.
      description: |
        A .glb, a self-contained .gltf, or multipart/form-data holding a .gltf and the files
        it names, each part named by the URI the glTF uses. URIs resolve only to the parts
        uploaded with it; `..`, absolute paths and URL schemes are refused.
      requestBody:
        required: true
        content:
          model/gltf-binary:
            schema: {type: string, contentMediaType: model/gltf-binary}
          model/gltf+json:
            schema: {type: string, contentMediaType: model/gltf+json}
          multipart/form-data:
            schema:
              type: object
              additionalProperties:
                type: string
                contentMediaType: application/octet-stream
      responses:
        '200':
          description: These parts were uploaded before; the same id.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Scene'}
        '201':
          description: Stored.
          headers:
            Location: {$ref: '#/components/headers/Location'}
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Scene'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
  /v1/scenes/{id}:
    parameters:
      - $ref: '#/components/parameters/Id'
    get:
      tags: [scenes]
      operationId: getScene
      summary: A scene's figures.
      responses:
        '200':
          description: The scene.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Scene'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
    delete:
      tags: [scenes]
      operationId: deleteScene
      summary: Forget a scene.
      responses:
        '204': {description: Deleted.}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '405': {$ref: '#/components/responses/MethodNotAllowed'}
  /v1/renders:
    post:
      tags: [renders]
      operationId: render
      summary: Render a request whose scene and probe are ids.
      parameters:
        - $ref: '#/components/parameters/Accept'
        - $ref: '#/components/parameters/IfNoneMatch'
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/RenderRequest'}
      responses:
        '200': {$ref: '#/components/responses/Image'}
        '304':
          description: The image named by If-None-Match is still the answer.
          headers:
            ETag: {$ref: '#/components/headers/ETag'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '406': {$ref: '#/components/responses/NotAcceptable'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '429': {$ref: '#/components/responses/TooManyRequests'}
        '503': {$ref: '#/components/responses/Unavailable'}
  /v1/render:
    post:
      tags: [renders]
      operationId: renderOneShot
      summary: Upload a scene and a probe and render them in one call.
      description: |
        Parts `scene` (.glb or .gltf), `probe` (.hdr or .exr) and `request` (the render
        request JSON, whose scene and probe fields the uploads replace); any other part is a
        file the scene's glTF names, named by its URI. A part left out keeps the request's id
        (or `default`).
      parameters:
        - $ref: '#/components/parameters/Accept'
        - $ref: '#/components/parameters/IfNoneMatch'
      requestBody:
        required: true
        content:
          multipart/form-data:
            schema:
              type: object
              properties:
                scene: {type: string, contentMediaType: application/octet-stream}
                probe: {type: string, contentMediaType: application/octet-stream}
                request: {$ref: '#/components/schemas/RenderRequest'}
              additionalProperties:
                type: string
                contentMediaType: application/octet-stream
      responses:
        '200': {$ref: '#/components/responses/Image'}
        '304':
          description: The image named by If-None-Match is still the answer.
          headers:
            ETag: {$ref: '#/components/headers/ETag'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '406': {$ref: '#/components/responses/NotAcceptable'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '429': {$ref: '#/components/responses/TooManyRequests'}
        '503': {$ref: '#/components/responses/Unavailable'}
  /v1/diff:
    post:
      tags: [diff]
      operationId: diff
      summary: Compare a test image with a reference, as `pemrender diff --json` does.
      description: |
        Parts `test` and `reference` (PNG, compared as sRGB with LDR-FLIP, or EXR, compared as
        linear HDR with HDR-FLIP) and optionally `thresholds` (JSON: fail, warn, fail_percent,
        pixel_threshold, percentiles; docs/diff.md). The answer is 200 whatever the verdict:
        the verdict is in the report.
      parameters:
        - name: heatmap
          in: query
          description: Add the FLIP heatmap (magma, with its legend) as a PNG data URI.
          schema: {type: boolean}
        - name: mask_alpha
          in: query
          description: Leave out pixels the reference's alpha does not cover.
          schema: {type: boolean}
        - name: ppd
          in: query
          description: The observer's pixels per degree (default 67.02).
          schema: {type: number, minimum: 1, maximum: 1000}
      requestBody:
        required: true
        content:
          multipart/form-data:
            schema:
              type: object
              required: [test, reference]
              properties:
                test: {type: string, contentMediaType: application/octet-stream}
                reference: {type: string, contentMediaType: application/octet-stream}
                thresholds: {type: object}
      responses:
        '200':
          description: The comparison.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/DiffReport'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '429': {$ref: '#/components/responses/TooManyRequests'}
        '503': {$ref: '#/components/responses/Unavailable'}
  /v1/batch:
    post:
      tags: [batch]
      operationId: submitBatch
      summary: Queue many renders; fetch their images as one zip when done.
      description: |
        A JSON list of render requests (application/json) or JSON Lines
        (application/x-ndjson), each with `output`: the image's name in the zip (a relative
        path ending in .png or .exr), or an object with `path` and the request's output
        options. Each request is admitted as POST /v1/renders admits it; one it refuses
        fails alone, with the reason in the job's items. The renders run one at a time
        through the render queue, so a batch never crowds out single renders.
      requestBody:
        required: true
        content:
          application/json:
            schema:
              type: array
              items: {$ref: '#/components/schemas/BatchRender'}
          application/x-ndjson:
            schema: {type: string}
      responses:
        '202':
          description: Queued.
          headers:
            Location: {$ref: '#/components/headers/Location'}
          content:
            application/json:
              schema: {$ref: '#/components/schemas/BatchJob'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '429': {$ref: '#/components/responses/TooManyRequests'}
  /v1/batch/{id}:
    parameters:
      - $ref: '#/components/parameters/BatchId'
    get:
      tags: [batch]
      operationId: getBatch
      summary: A batch's progress and each item's state.
      responses:
        '200':
          description: The batch.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/BatchJob'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
    delete:
      tags: [batch]
      operationId: deleteBatch
      summary: Cancel a batch and delete its images.
      responses:
        '204': {description: Deleted.}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
  /v1/batch/{id}/outputs.zip:
    parameters:
      - $ref: '#/components/parameters/BatchId'
    get:
      tags: [batch]
      operationId: getBatchOutputs
      summary: The images of a finished batch, as a zip of stored entries named by `output`.
      responses:
        '200':
          description: The zip; failed items are left out (the job says why).
          content:
            application/zip:
              schema: {type: string, contentMediaType: application/zip}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409':
          description: The batch is still queued or running.
          content:
            application/problem+json:
              schema: {$ref: '#/components/schemas/Problem'}
components:
  securitySchemes:
    bearer:
      type: http
      scheme: bearer
  parameters:
    BatchId:
      name: id
      in: path
      required: true
      description: The id POST /v1/batch gave (32 hex digits).
      schema: {type: string, pattern: '^[0-9a-f]{32}$'}
    Id:
      name: id
      in: path
      required: true
      description: A content id (32 hex digits) or `default`.
      schema: {type: string, pattern: '^([0-9a-f]{32}|default)$'}
    Lights:
      name: lights
      in: query
      required: false
      description: How many regions the median cut makes (default 16).
      schema: {type: integer, minimum: 1, default: 16}
    Accept:
      name: Accept
      in: header
      required: false
      description: image/png or image/x-exr; used when the request names no output.format.
      schema: {type: string}
    IfNoneMatch:
      name: If-None-Match
      in: header
      required: false
      schema: {type: string}
  headers:
    Location:
      description: The new resource.
      schema: {type: string}
    ETag:
      description: Hash of the request, its input ids and the renderer version.
      schema: {type: string}
    AssetETag:
      description: Hash of the file's bytes.
      schema: {type: string}
    ContentSecurityPolicy:
      description: Scripts, styles and connections to this origin only; images also from blob and data URLs.
      schema: {type: string}
  schemas:
    Problem:
      type: object
      description: RFC 9457 problem details.
      required: [type, title, status, detail]
      properties:
        type: {type: string}
        title: {type: string}
        status: {type: integer, minimum: 400, maximum: 599}
        detail: {type: string}
        field: {type: string, description: The JSON path of the request field at fault.}
    Status:
      type: object
      required: [version, draining, device, queue, caches, stored, resident_bytes, limits]
      properties:
        version: {type: string}
        draining: {type: boolean, description: SIGTERM came; no new work is taken.}
        device:
          type: object
          required: [name, type, driver, vulkan, unavailable, recreations]
          properties:
            name: {type: string}
            type: {type: string, enum: [discrete, integrated, virtual, cpu, other]}
            driver: {type: string}
            vulkan: {type: string, description: The device's Vulkan version.}
            unavailable:
              type: string
              description: Why renders cannot use the device now (being recreated after a loss, or it could not be reopened); empty when they can.
            recreations: {type: integer, minimum: 0, description: Times the device was reopened after a loss or a fence timeout.}
        queue:
          type: object
          required: [depth, capacity, running, workers]
          properties:
            depth: {type: integer, minimum: 0, description: Renders waiting to start.}
            capacity: {type: integer, minimum: 1}
            running: {type: integer, minimum: 0}
            workers: {type: integer, minimum: 1, description: Renders that run at once.}
        caches:
          type: array
          items:
            type: object
            required: [name, entries, bytes, budget_bytes, hits, misses, evictions]
            properties:
              name: {type: string, enum: [probes, lighting, scenes, shadow_maps, results]}
              entries: {type: integer, minimum: 0}
              bytes: {type: integer, minimum: 0}
              budget_bytes: {type: integer, minimum: 0}
              hits: {type: integer, minimum: 0}
              misses: {type: integer, minimum: 0}
              evictions: {type: integer, minimum: 0}
        stored:
          type: object
          required: [probes, scenes]
          properties:
            probes: {type: integer, minimum: 0, description: Uploaded probes (not counting `default`).}
            scenes: {type: integer, minimum: 0}
        resident_bytes: {type: integer, minimum: 0}
        limits:
          type: object
          required: [body_bytes, output_pixels, lights, shadow_map_size, reference_samples]
          properties:
            body_bytes: {type: integer}
            output_pixels: {type: integer}
            lights: {type: integer}
            shadow_map_size: {type: integer}
            reference_samples: {type: integer}
    Probe:
      type: object
      required: [id, width, height, peak, mean, energy, notes]
      properties:
        id: {type: string}
        width: {type: integer, minimum: 1}
        height: {type: integer, minimum: 1}
        peak: {type: number, description: Largest texel luminance (Rec. 709 Y).}
        mean: {type: number, description: Solid-angle-weighted mean luminance.}
        energy:
          type: array
          description: RGB radiant energy over the sphere.
          items: {type: number}
          minItems: 3
          maxItems: 3
        notes:
          type: array
          items: {type: string}
    ProbeLights:
      type: object
      required: [file, width, height, peak, mean, energy, lights]
      properties:
        file: {type: string, description: The probe's id.}
        width: {type: integer}
        height: {type: integer}
        peak: {type: number}
        mean: {type: number}
        energy: {$ref: '#/components/schemas/Vec3'}
        notes:
          type: array
          items: {type: string}
        lights:
          type: array
          items:
            type: object
            description: A region and its placeholder light (direction, energy, solid angle, bounds).
    Scene:
      type: object
      required: [id, triangles, materials, bounds, extensions_used, warnings]
      properties:
        id: {type: string}
        triangles: {type: integer, minimum: 0}
        materials: {type: integer, minimum: 0}
        bounds:
          type: object
          required: [min, max]
          properties:
            min: {$ref: '#/components/schemas/Vec3'}
            max: {$ref: '#/components/schemas/Vec3'}
        extensions_used:
          type: array
          items: {type: string}
        warnings:
          type: array
          items: {type: string}
        view:
          $ref: '#/components/schemas/Camera'
          description: The camera a request without one renders from (the scene's own, else the automatic view).
    DiffReport:
      type: object
      description: Every metric, the verdict, its reasons, the worst pixel and the thresholds used (docs/diff.md).
      required: [verdict]
      properties:
        verdict: {type: string, enum: [pass, warn, fail]}
        reasons:
          type: array
          items: {type: string}
        heatmap: {type: string, description: 'With ?heatmap=true: data:image/png;base64,...'}
      additionalProperties: true
    BatchRender:
      type: object
      description: A render request (RenderRequest) with `output`, the image's name in the zip.
      required: [output]
      properties:
        output:
          oneOf:
            - {type: string}
            - type: object
              required: [path]
              properties:
                path: {type: string}
      additionalProperties: true
    BatchJob:
      type: object
      required: [id, state, total, done, failed, items]
      properties:
        id: {type: string}
        state: {type: string, enum: [queued, running, done, cancelled]}
        total: {type: integer}
        done: {type: integer}
        failed: {type: integer}
        elapsed_s: {type: number}
        outputs: {type: string, description: The zip's path.}
        items:
          type: array
          items:
            type: object
            required: [output, state]
            properties:
              output: {type: string}
              state: {type: string, enum: [waiting, done, failed]}
              error: {type: string}
              render_ms: {type: number}
              bytes: {type: integer}
    Camera:
      type: object
      required: [position, target]
      properties:
        position: {$ref: '#/components/schemas/Vec3'}
        target: {$ref: '#/components/schemas/Vec3'}
        up: {$ref: '#/components/schemas/Vec3'}
        yfov_deg: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 180}
    Vec3:
      type: array
      items: {type: number}
      minItems: 3
      maxItems: 3
    RenderRequest:
      type: object
      description: |
        The render request the command line also reads (api/render_request.hpp); unknown
        fields are refused naming them, except `name`, `reference`, `pose` and `x-...`.
      properties:
        scene: {type: string, description: A scene id or `default`.}
        probe: {type: string, description: A probe id or `default`.}
        probe_rotation_deg: {type: number}
        camera: {$ref: '#/components/schemas/Camera'}
        width: {type: integer, minimum: 1}
        height: {type: integer, minimum: 1}
        quality: {type: string, enum: [draft, balanced, high, reference]}
        lights: {type: integer, minimum: 1}
        light_split: {type: string}
        shadow_map_size: {type: integer, minimum: 1}
        pem_width: {type: integer, minimum: 1}
        pem_filter: {type: string, enum: [fast, exact]}
        samples: {type: integer, minimum: 1}
        seed: {type: integer, minimum: 0, maximum: 4294967295, description: "Reference quality only: the tracer's random sequence (default 1)."}
        reference_model: {type: string, enum: [gltf, gltf_averaged_diffuse, pem]}
        visibility: {type: string, enum: [shadow_maps, ray_traced]}
        visibility_samples: {type: integer, minimum: 1, maximum: 4096}
        material_override: {type: string, enum: [none, lambert, mirror]}
        glossiness: {type: number, minimum: 0, maximum: 1}
        background: {}
        output:
          type: object
          properties:
            format: {type: string, enum: [png, exr]}
            exposure: {type: number}
            tonemap: {type: string, enum: [linear, aces, neutral]}
            bit_depth: {type: integer, enum: [8, 16]}
            half: {type: boolean}
  responses:
    Image:
      description: The rendered image.
      headers:
        ETag: {$ref: '#/components/headers/ETag'}
        X-Render-Ms:
          description: Milliseconds the render and its encoding took.
          schema: {type: integer}
        X-PEM-Cache:
          description: Whether the PEM stacks came from the cache (absent when the frame needed none).
          schema: {type: string, enum: [hit, miss]}
        X-Result-Cache:
          description: Whether the image came from the cache of recent results.
          schema: {type: string, enum: [hit, miss]}
        Server-Timing:
          description: Milliseconds per stage (queue, probe, scene, gbuffer, lighting, shadow-maps, shading, encode).
          schema: {type: string}
      content:
        image/png:
          schema: {type: string, contentMediaType: image/png}
        image/x-exr:
          schema: {type: string, contentMediaType: image/x-exr}
    BadRequest:
      description: Malformed JSON, a bad field (named in `field`) or a malformed body.
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    Unauthorized:
      description: A bearer token is needed.
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    NotFound:
      description: No such id.
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    MethodNotAllowed:
      description: The method is not allowed on this path (the built-in inputs cannot be deleted).
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    NotAcceptable:
      description: Accept allows neither image/png nor image/x-exr.
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    TooLarge:
      description: The body, the input or the predicted work is over a limit.
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    UnsupportedMediaType:
      description: The body's Content-Type is not one this route takes.
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    Unprocessable:
      description: The probe or scene cannot be read or is invalid; the parser's reason.
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    TooManyRequests:
      description: The render queue is full.
      headers:
        Retry-After:
          schema: {type: integer}
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    Unavailable:
      description: Draining, the queue full, the deadline passed before the render could start, or the device failed.
      headers:
        Retry-After:
          schema: {type: integer}
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
