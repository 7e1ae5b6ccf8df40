-- wrk script for POST /v1/renders: every request is a new view (an orbit step) of one
-- scene under one probe, so the result cache never answers and the PEM stacks, scene and
-- shadow maps are reused, as for a client walking around a model.
-- Environment: PEM_SCENE, PEM_PROBE (ids), PEM_SIZE, PEM_QUALITY, PEM_CENTRE "x,y,z", PEM_DISTANCE,
-- PEM_RUN (a number per run, so one run never repeats another's views).
local threads = {}
local next_id = 0

function setup(thread)
  thread:set("id", next_id)
  next_id = next_id + 1
  table.insert(threads, thread)
end

function init(args)
  counter = 0
  statuses = {}
  scene = os.getenv("PEM_SCENE") or "default"
  probe = os.getenv("PEM_PROBE") or "default"
  size = tonumber(os.getenv("PEM_SIZE") or "256")
  quality = os.getenv("PEM_QUALITY") or "balanced"
  local c = os.getenv("PEM_CENTRE") or "0,0.5,0"
  cx, cy, cz = c:match("([^,]+),([^,]+),([^,]+)")
  cx, cy, cz = tonumber(cx), tonumber(cy), tonumber(cz)
  distance = tonumber(os.getenv("PEM_DISTANCE") or "5")
  run = tonumber(os.getenv("PEM_RUN") or "0")
end

request = function()
  counter = counter + 1
  -- Threads interleave their steps, so no two requests repeat a view.
  local step = (run * 1000000 + counter) * 64 + id
  local angle = step * 0.000731
  local body = string.format(
    '{"scene":"%s","probe":"%s","width":%d,"height":%d,"quality":"%s",' ..
    '"camera":{"position":[%.6f,%.6f,%.6f],"target":[%.6f,%.6f,%.6f],"yfov_deg":40}}',
    scene, probe, size, size, quality,
    cx + distance * math.sin(angle), cy + 0.35 * distance, cz + distance * math.cos(angle), cx, cy, cz)
  return wrk.format("POST", "/v1/renders", {["Content-Type"] = "application/json", ["Accept"] = "image/png"}, body)
end

response = function(status, headers, body)
  statuses[status] = (statuses[status] or 0) + 1
end

done = function(summary, latency, requests)
  local totals = {}
  for _, t in ipairs(threads) do
    local s = t:get("statuses")
    for code, n in pairs(s) do totals[code] = (totals[code] or 0) + n end
  end
  local parts = {}
  for code, n in pairs(totals) do table.insert(parts, string.format('"%d":%d', code, n)) end
  io.write(string.format(
    'RESULT {"requests":%d,"seconds":%.3f,"rps":%.4f,"p50_ms":%.1f,"p90_ms":%.1f,"p99_ms":%.1f,' ..
    '"max_ms":%.1f,"errors":{"connect":%d,"read":%d,"write":%d,"timeout":%d},"statuses":{%s}}\n',
    summary.requests, summary.duration / 1e6, summary.requests / (summary.duration / 1e6),
    latency:percentile(50) / 1e3, latency:percentile(90) / 1e3, latency:percentile(99) / 1e3, latency.max / 1e3,
    summary.errors.connect, summary.errors.read, summary.errors.write, summary.errors.timeout,
    table.concat(parts, ",")))
end
