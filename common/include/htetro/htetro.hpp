// Umbrella header of the hTetro kinematics core.
#pragma once

#include "htetro/concurrency.hpp"
#include "htetro/forward_kinematics.hpp"
#include "htetro/icr_locator.hpp"
#include "htetro/module_controller.hpp"
#include "htetro/module_targets.hpp"
#include "htetro/params.hpp"
#include "htetro/pid.hpp"
#include "htetro/scalar_math.hpp"
#include "htetro/shape.hpp"
#include "htetro/steering_transient.hpp"
#include "htetro/twist.hpp"
#include "htetro/wheel_rates.hpp"
