-- flicker.lua: a failing fluorescent tube. Its light (the script's entity) hums at a slightly
-- uneven intensity and now and then drops out for a moment, all from the script's seeded
-- random source, so two runs of a level flicker identically.
-- params: base = intensity (the light's own at spawn), hum = relative wobble (0.15),
--         dropout = chance per tick of going dark (0.02), dark = longest blackout in s (0.25)
local hum = tonumber(params.hum) or 0.15
local dropout = tonumber(params.dropout) or 0.02
local dark = tonumber(params.dark) or 0.25
local base
local dark_left = 0

function on_spawn()
  base = tonumber(params.base) or halogen.get_light(self).intensity
  dark_left = 0
end

function on_update(dt)
  if dark_left > 0 then
    dark_left = dark_left - dt
    if dark_left <= 0 then halogen.set_light(self, { enabled = true }) end
    return
  end
  if math.random() < dropout then
    dark_left = 0.03 + math.random() * (dark - 0.03)
    halogen.set_light(self, { enabled = false })
  else
    halogen.set_light(self, { intensity = base * (1 - hum + hum * math.random()), enabled = true })
  end
end
