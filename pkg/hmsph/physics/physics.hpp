// hmsph physics core: everything in one include.
#pragma once

#include "hmsph/physics/cohesive_law.hpp"
#include "hmsph/physics/elasticity.hpp"
#include "hmsph/physics/fracturing_particle.hpp"
#include "hmsph/physics/interface.hpp"
#include "hmsph/physics/kernels.hpp"
#include "hmsph/physics/material.hpp"
#include "hmsph/physics/moisture.hpp"
#include "hmsph/physics/sph.hpp"
#include "hmsph/physics/types.hpp"
