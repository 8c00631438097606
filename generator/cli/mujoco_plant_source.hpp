#pragma once
// The spec's plant block as C++ source for the MuJoCo plant (runtime/pcdgen/mujoco_plant.hpp):
// the data of `pcdgen simulate --plant mujoco`'s generated main and of the header that the Python
// module's simulate(plant="mujoco") is compiled with (templates/mujoco_plant.hpp.mustache).
#include <kainjow/mustache.hpp>
#include <set>
#include <string>

#include "spec/plant_block.hpp"

namespace pcdgen::cli {

// Sets the plant block's mapping (joints, actuators, slip_geoms, friction, slip_threshold, plant_line,
// plant_column) in `data`. Its names are MJCF identifiers (spec/plant_block.cpp), safe in a C++
// string literal.
void set_mujoco_plant_data(const PlantBlock& p, kainjow::mustache::data& data);

// The keys set_mujoco_plant_data sets, at any depth.
const std::set<std::string>& mujoco_plant_keys();

// The header <system>/<system>_mujoco_plant.hpp: pcdgen_plant_<system>::mujoco_plant(), the block
// with plant.mjcf as the spec writes it (relative to the spec's folder; resolved when a run uses it).
std::string mujoco_plant_header(const PlantBlock& p, const std::string& system, const std::string& spec_hash);

}  // namespace pcdgen::cli
