// The shared vocabulary of stylespheres: include this to use ss::core.
#pragma once

#include "ss/core/atlas.hpp"
#include "ss/core/bilinear.hpp"
#include "ss/core/cancel.hpp"
#include "ss/core/check.hpp"
#include "ss/core/data_paths.hpp"
#include "ss/core/file_io.hpp"
#include "ss/core/gbuffer.hpp"
#include "ss/core/image.hpp"
#include "ss/core/image_io.hpp"
#include "ss/core/inner_band.hpp"
#include "ss/core/lit_sphere.hpp"
#include "ss/core/rim_ink.hpp"
#include "ss/core/rng.hpp"
#include "ss/core/surroundings.hpp"
