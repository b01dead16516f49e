// adrc/adrc.hpp — convenience header: every core (Eigen-only) component of adrc.
#pragma once

#include "adrc/butterworth.hpp"
#include "adrc/closed_loop.hpp"
#include "adrc/controller.hpp"
#include "adrc/exceptions.hpp"
#include "adrc/ideal_controller.hpp"
#include "adrc/play_operator.hpp"
#include "adrc/plant.hpp"
#include "adrc/reference.hpp"
#include "adrc/saturation.hpp"
#include "adrc/sliding_mode_observer.hpp"
#include "adrc/switching.hpp"
#include "adrc/cascade_analysis.hpp"
#include "adrc/describing_function.hpp"
#include "adrc/sampled_controller.hpp"
