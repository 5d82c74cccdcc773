// Void ratio e = V_voids / V_solid = V_total / V_solid − 1 (paper Fig. 8).
//
// The solid volume is the sum of the body volumes, each body's mass divided by its density:
// for a clump that is the volume of the real particle (its shape template's mass properties),
// not the volume of its overlapping member spheres, so the same code serves spheres and clumps.
#pragma once

#include "engine/physics/bodies.h"

namespace graindem {

// Σ_b m_b / ρ [m³].
double SolidVolume(const Bodies& bodies, double density);
// e = total / solid − 1 (solid > 0).
double VoidRatio(double total_volume, double solid_volume);

}  // namespace graindem
