// The exact reference plate of a scene, shared by renderCheckPlate and renderCheckReference.
#pragma once
#include "clouds/check.h"
#include "clouds/textures.h"

namespace clouds::check {

/// The scene's plate rendered with `textures`, as a CheckPlate with its camera and scene.
CheckPlate exactReference(const Scene& scene, const TextureSet& textures);

}  // namespace clouds::check
