// Procedural styles with ground truth, and analytic targets: include this to use ss::procedural.
#pragma once

#include "ss/procedural/style.hpp"
#include "ss/procedural/surroundings.hpp"
#include "ss/procedural/target.hpp"
