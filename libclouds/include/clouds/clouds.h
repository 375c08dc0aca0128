// libclouds: umbrella header of the public API.
#pragma once
#include "clouds/check.h"
#include "clouds/error.h"
#include "clouds/image.h"
#include "clouds/image_io.h"
#include "clouds/noise.h"
#include "clouds/query.h"
#include "clouds/renderer.h"
#include "clouds/scene.h"
#include "clouds/terrain.h"
#include "clouds/textures.h"
