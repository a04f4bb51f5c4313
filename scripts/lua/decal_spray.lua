-- decal_spray.lua: sprays decals on a wall. Every `interval` seconds it puts one at a random
-- spot within `spread` of its own position on the wall's plane, and on every "hit" event on
-- the wall (params.wall names it; without it, any hit) one where the shot landed. Decals live
-- `lifetime` seconds (ageing and removal are gameplay's).
-- params: wall = name, normal = "x,y,z" of the wall (0,0,1), interval = s (0.5; 0: only hits),
--         spread = m (1), size = m (0.4), lifetime = s (10), material = index (0)
local function parse_vec(text, default)
  if not text then return default end
  local x, y, z = string.match(text, "^%s*([^,]+),([^,]+),([^,]+)%s*$")
  return { x = tonumber(x), y = tonumber(y), z = tonumber(z) }
end

local normal = parse_vec(params.normal, { x = 0, y = 0, z = 1 })
local interval = tonumber(params.interval) or 0.5
local spread = tonumber(params.spread) or 1.0
local size = tonumber(params.size) or 0.4
local lifetime = tonumber(params.lifetime) or 10
local material = math.tointeger(tonumber(params.material) or 0)
local wall = nil
sprayed = 0  -- global: tests and tools read it

local function cross(a, b)
  return { x = a.y * b.z - a.z * b.y, y = a.z * b.x - a.x * b.z, z = a.x * b.y - a.y * b.x }
end

local function normalize(v)
  local len = math.sqrt(v.x * v.x + v.y * v.y + v.z * v.z)
  return { x = v.x / len, y = v.y / len, z = v.z / len }
end

-- Two directions along the wall.
local up = math.abs(normal.y) < 0.9 and { x = 0, y = 1, z = 0 } or { x = 1, y = 0, z = 0 }
local tangent = normalize(cross(up, normal))
local bitangent = cross(normal, tangent)

local function spray(position, n)
  halogen.spawn_decal({ position = position, normal = n, size = size, lifetime = lifetime, material = material })
  sprayed = sprayed + 1
end

function on_spawn()
  if params.wall then wall = halogen.find(params.wall) end
  if interval > 0 and self then
    halogen.every(interval, function()
      local p = halogen.get_position(self)
      local u = (math.random() * 2 - 1) * spread
      local v = (math.random() * 2 - 1) * spread
      spray({ x = p.x + u * tangent.x + v * bitangent.x,
              y = p.y + u * tangent.y + v * bitangent.y,
              z = p.z + u * tangent.z + v * bitangent.z }, normal)
    end)
  end
end

function on_event(name, data)
  if name ~= "hit" then return end
  if params.wall and data.entity ~= wall then return end
  local n = data.normal
  if n.x == 0 and n.y == 0 and n.z == 0 then n = normal end  -- a hit without a normal
  spray(data.position, n)
end
