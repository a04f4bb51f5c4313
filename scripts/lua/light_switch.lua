-- light_switch.lua: a wall switch. A "use" event whose entity is this switch toggles every
-- light named in params.lights: they all go to the opposite of the first one's state. Then it
-- raises "switched" (value 1 on, 0 off) for whoever listens.
-- params: lights = "lamp_a,lamp_b"
local function targets()
  local found = {}
  for name in string.gmatch(params.lights or "", "[^,%s]+") do
    for _, e in ipairs(halogen.find_all(name)) do
      if halogen.has_light(e) then found[#found + 1] = e end
    end
  end
  return found
end

function on_event(name, data)
  if name ~= "use" or data.entity ~= self then return end
  local lights = targets()
  if #lights == 0 then
    halogen.log("switch", halogen.name(self) or halogen.describe(self), "controls no light")
    return
  end
  local on = not halogen.get_light(lights[1]).enabled
  for _, e in ipairs(lights) do halogen.set_light(e, { enabled = on }) end
  halogen.raise("switched", { entity = self, source = data.source, value = on and 1 or 0 })
end
