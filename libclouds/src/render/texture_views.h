// Kernel views (plain pointers and sizes) of a TextureSet.
#pragma once
#include <vector>

#include "clouds/textures.h"
#include "kernel/types.h"

namespace clouds {

/// The kernels' copies of the texel buffers: 2D textures with 4 bytes of padding (the SIMD
/// kernels gather 32 bits at byte offsets), volumes as rows of y-neighbour pairs
/// (kernel::VolumeLevelView); owned by the caller for the life of the views.
using PaddedTextures = std::vector<std::vector<uint8_t>>;

/// Bytes of an n^3 volume level in kernel::VolumeLevelView's rows (with the padding).
size_t volumeRowsSize(int n);
/// Cubic single-channel volume level v in kernel::VolumeLevelView's rows.
void fillVolumeRows(const Volume8& v, std::vector<uint8_t>& rows);

/// Kernel views of a texture set, pointing into `storage`, or for a set from loadTextures
/// into the layouts kept with it (render/prepared_textures.h; `storage` is then untouched).
/// Throws Error for a volume level that is not a cubic power-of-two single-channel volume.
kernel::ShaderTextures makeShaderTextures(const TextureSet& t, PaddedTextures& storage);

}  // namespace clouds
