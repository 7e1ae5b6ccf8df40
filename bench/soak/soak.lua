-- wrk script for the soak (bench/soak/run_soak.py): a fixed mix of valid and invalid
-- requests and uploads, one kind after another per connection, each answer counted by
-- status (a 503 past the render deadline apart), every other 5xx kept with its detail.
-- wrk does not pair an answer with its request across reconnects, so the driver checks
-- each kind's answer with a prober of its own beside this load.
-- Environment: PEM_SOAK_DIR (the upload files the driver wrote), PEM_RUN.
local threads = {}
local next_id = 0

function setup(thread)
  thread:set("id", next_id)
  next_id = next_id + 1
  table.insert(threads, thread)
end

local function slurp(name)
  local f = assert(io.open(os.getenv("PEM_SOAK_DIR") .. "/" .. name, "rb"))
  local data = f:read("*a")
  f:close()
  return data
end

function init(args)
  counter = 0
  counts = {}
  failures = {}
  run = tonumber(os.getenv("PEM_RUN") or "0")
  probe_hdr = slurp("probe.hdr")
  probe_truncated = slurp("probe-truncated.hdr")
  scene_glb = slurp("scene.glb")
  scene_bad = slurp("scene-bad.glb")
  multipart_body = slurp("render.multipart")
  multipart_type = slurp("render.multipart.type")
end

local json = {["Content-Type"] = "application/json", ["Accept"] = "image/png"}

local function render_body(step, size, quality)
  local angle = step * 0.000731
  return string.format(
    '{"width":%d,"height":%d,"quality":"%s","camera":{"position":[%.6f,1.75,%.6f],"target":[0,0.5,0],"yfov_deg":40}}',
    size, size, quality, 5 * math.sin(angle), 5 * math.cos(angle))
end

-- Each entry: a name and a function of the step giving the request. Valid renders are
-- half the mix, so the render queue stays saturated.
local kinds = {
  {"render_new_view", function(s) return wrk.format("POST", "/v1/renders", json, render_body(s, 96, "draft")) end},
  {"render_new_view", function(s) return wrk.format("POST", "/v1/renders", json, render_body(s, 128, "balanced")) end},
  {"render_repeat", function(s) return wrk.format("POST", "/v1/renders", json, render_body(0, 96, "draft")) end},
  {"render_new_view", function(s) return wrk.format("POST", "/v1/renders", json, render_body(s, 64, "draft")) end},
  {"render_multipart", function(s) return wrk.format("POST", "/v1/render", {["Content-Type"] = multipart_type}, multipart_body) end},
  {"bad_json", function(s) return wrk.format("POST", "/v1/renders", json, '{"width": 64, "height": ') end},
  {"bad_field", function(s) return wrk.format("POST", "/v1/renders", json, '{"width": 64, "hieght": 64}') end},
  {"over_limit", function(s) return wrk.format("POST", "/v1/renders", json, '{"width": 8192, "height": 8192, "lights": 256}') end},
  {"unknown_scene", function(s) return wrk.format("POST", "/v1/renders", json, '{"scene": "0123456789abcdef", "width": 32, "height": 32}') end},
  {"probe_upload", function(s) return wrk.format("POST", "/v1/probes", {["Content-Type"] = "image/vnd.radiance"}, probe_hdr) end},
  {"probe_truncated", function(s) return wrk.format("POST", "/v1/probes", {["Content-Type"] = "image/vnd.radiance"}, probe_truncated) end},
  {"scene_upload", function(s) return wrk.format("POST", "/v1/scenes", {["Content-Type"] = "model/gltf-binary"}, scene_glb) end},
  {"scene_bad", function(s) return wrk.format("POST", "/v1/scenes", {["Content-Type"] = "model/gltf-binary"}, scene_bad) end},
  {"metrics", function(s) return wrk.format("GET", "/metrics") end},
  {"health", function(s) return wrk.format("GET", "/healthz") end},
  {"render_new_view", function(s) return wrk.format("POST", "/v1/renders", json, render_body(s, 80, "draft")) end},
}

request = function()
  counter = counter + 1
  local step = (run * 1000000 + counter) * 64 + id
  return kinds[(counter - 1) % #kinds + 1][2](step)
end

response = function(status, headers, body)
  local answer = tostring(status)
  if status == 503 and body:find("deadline", 1, true) then answer = "503 deadline" end
  counts[answer] = (counts[answer] or 0) + 1
  if status >= 500 and answer ~= "503 deadline" and #failures < 20 then
    table.insert(failures, status .. " " .. body:sub(1, 200))
  end
end

local function quote(s)
  return '"' .. s:gsub('\\', '\\\\'):gsub('"', '\\"'):gsub('[%c]', ' ') .. '"'
end

done = function(summary, latency, requests)
  local totals, fails = {}, {}
  for _, t in ipairs(threads) do
    for key, n in pairs(t:get("counts")) do totals[key] = (totals[key] or 0) + n end
    for _, f in ipairs(t:get("failures")) do table.insert(fails, quote(f)) end
  end
  local parts = {}
  for key, n in pairs(totals) do table.insert(parts, string.format('%s:%d', quote(key), n)) end
  io.write(string.format(
    'RESULT {"requests":%d,"seconds":%.3f,"rps":%.3f,"p50_ms":%.1f,"p90_ms":%.1f,"p99_ms":%.1f,"max_ms":%.1f,' ..
    '"socket_errors":{"connect":%d,"read":%d,"write":%d,"timeout":%d},"non_2xx_3xx":%d,"answers":{%s},"server_errors":[%s]}\n',
    summary.requests, summary.duration / 1e6, summary.requests / (summary.duration / 1e6),
    latency:percentile(50) / 1e3, latency:percentile(90) / 1e3, latency:percentile(99) / 1e3, latency.max / 1e3,
    summary.errors.connect, summary.errors.read, summary.errors.write, summary.errors.timeout, summary.errors.status,
    table.concat(parts, ","), table.concat(fails, ",")))
end
