// Which lights each 8 x 8 tile of the frame needs (renderer/frame/light_culling.hpp):
// word 0 the masks' words per tile (0: no masks, every light needed), word 1 where the
// masks start, then the index of each of the frame's lights in the culled set; the masks,
// per tile over that set. A shading workgroup is one tile, so a light that no pixel of
// the tile can take energy from costs the whole group no lookup.
layout(std430, binding = LIGHT_TILES_BINDING) readonly buffer LightTiles { uint light_tiles[]; };

// This workgroup's mask: its first word, or none.
struct TileMask {
  bool every_light;
  uint first_word;
};

TileMask tile_mask() {
  uint words = light_tiles[0];
  uint tile = (gl_WorkGroupID.y + params.first_row / 8u) * ((params.frame_size.x + 7u) / 8u) + gl_WorkGroupID.x;
  return TileMask(words == 0u, light_tiles[1] + tile * words);
}

bool tile_needs(TileMask m, uint light) {
  if (m.every_light) return true;
  uint bit = light_tiles[2u + light];
  return (light_tiles[m.first_word + (bit >> 5)] & (1u << (bit & 31u))) != 0u;
}
