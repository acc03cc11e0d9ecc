// The whole public C++ API of robodyn.
#pragma once

#include "robodyn/aba.hpp"
#include "robodyn/crba.hpp"
#include "robodyn/data.hpp"
#include "robodyn/dh.hpp"
#include "robodyn/elastic.hpp"
#include "robodyn/energy.hpp"
#include "robodyn/friction.hpp"
#include "robodyn/kinematics.hpp"
#include "robodyn/model.hpp"
#include "robodyn/momentum.hpp"
#include "robodyn/rnea.hpp"
#include "robodyn/rotors.hpp"
#include "robodyn/spatial.hpp"
#include "robodyn/stiction.hpp"
#include "robodyn/urdf.hpp"
