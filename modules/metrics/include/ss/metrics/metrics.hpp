// Image and source-map measures for stylisation experiments: include this to use ss::metrics.
#pragma once

#include "ss/metrics/compare.hpp"
#include "ss/metrics/fidelity.hpp"
#include "ss/metrics/patch_distance.hpp"
#include "ss/metrics/region.hpp"
#include "ss/metrics/source_map.hpp"
#include "ss/metrics/texture.hpp"
#include "ss/metrics/tone.hpp"
