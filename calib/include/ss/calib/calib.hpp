// Sphere calibration (ss::calib): include this to use ss_calib.
#pragma once

#include "ss/calib/calibrate.hpp"
#include "ss/calib/ellipse.hpp"
#include "ss/calib/surroundings.hpp"
