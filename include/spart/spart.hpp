// spart/spart.hpp - everything in the header-only core.
#pragma once

#include "spart/attitude.hpp"
#include "spart/config.hpp"
#include "spart/error.hpp"
#include "spart/kinematics/forward_kinematics.hpp"
#include "spart/kinematics/jacobian.hpp"
#include "spart/kinematics/kinematics_data.hpp"
#include "spart/kinematics/natural_orthogonal_complement.hpp"
#include "spart/kinematics/velocities.hpp"
#include "spart/model/convert.hpp"
#include "spart/model/dh.hpp"
#include "spart/model/model.hpp"
#include "spart/model/nps_arm.hpp"
#include "spart/model/validate.hpp"
#include "spart/spatial.hpp"
#include "spart/version.hpp"
