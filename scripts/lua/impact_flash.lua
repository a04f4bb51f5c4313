-- impact_flash.lua: a level script. Every shot that hits something ("hit" events) lights the
-- impact: a small warm point light spawned just off the surface, destroyed `lifetime` seconds
-- later. Rapid fire keeps several alive at once; each lives on its own timer.
-- params: lifetime = s (0.25), radius = m (2.5), intensity (2)
local lifetime = tonumber(params.lifetime) or 0.25
local radius = tonumber(params.radius) or 2.5
local intensity = tonumber(params.intensity) or 2.0
flashes = 0  -- global: tests and tools read it

function on_event(name, data)
  if name ~= "hit" then return end
  local p, n = data.position, data.normal
  local light = halogen.spawn({
    name = "impact_flash",
    position = { x = p.x + n.x * 0.15, y = p.y + n.y * 0.15, z = p.z + n.z * 0.15 },
    light = { type = "point", radius = radius, intensity = intensity * (0.75 + 0.5 * math.random()),
              color = { r = 1.0, g = 0.62, b = 0.3 } },
  })
  flashes = flashes + 1
  halogen.after(lifetime, function()
    if halogen.exists(light) then halogen.destroy(light) end
  end)
end
