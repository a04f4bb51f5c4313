-- alarm.lua: a rotating alarm beacon. Turns its spot lights red and sweeps them round the
-- vertical axis, tilted down by `pitch`, spread evenly round the circle.
-- Its spot lights: the script's own entity when it is a spot light, and every spot light named
-- in params.lights (comma-separated names).
-- params: lights = "beacon_a,beacon_b", speed = degrees per second (180), pitch = degrees (-20),
--         phase = starting yaw in degrees (0)
local speed = tonumber(params.speed) or 180
local pitch = tonumber(params.pitch) or -20
local yaw = tonumber(params.phase) or 0
local spots = {}

local function is_spot(e)
  return halogen.has_light(e) and halogen.get_light(e).type == "spot"
end

function on_spawn()
  spots = {}
  if self and is_spot(self) then spots[#spots + 1] = self end
  for name in string.gmatch(params.lights or "", "[^,%s]+") do
    for _, e in ipairs(halogen.find_all(name)) do
      if e ~= self and is_spot(e) then spots[#spots + 1] = e end
    end
  end
  for _, e in ipairs(spots) do
    halogen.set_light(e, { color = { r = 1.0, g = 0.05, b = 0.02 }, enabled = true })
  end
end

function on_update(dt)
  yaw = (yaw + speed * dt) % 360
  local share = 360 / math.max(#spots, 1)
  for i, e in ipairs(spots) do
    if halogen.exists(e) then
      halogen.set_euler(e, { x = pitch, y = yaw + (i - 1) * share, z = 0 })
    end
  end
end
