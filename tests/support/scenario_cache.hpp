#pragma once
// Shipped scenarios simulated once per build of the simulator and kept in the build folder, for the tests
// that read the same simulation from separate processes (ctest runs every test in its own): the regression
// suite and test_radar_sim's realism properties. Without it a fresh suite simulated every shipped scenario
// six times.

#include <string>

#include "sim/scenario.hpp"

namespace mrio::test {

/// simulate(load_scenario(scenario_file), 2): the whole scenario with its own seed, the dataset and every
/// frame's truth (the scene, the walker paths and the timings are not kept). Read from
/// MRIO_BINARY_DIR/test_cache/scenarios, or simulated and stored there under a lock, so that tests started
/// together simulate it once. A missing, foreign or damaged entry is simulated again; a new entry removes
/// the scenario's older ones.
sim::SimulationResult cached_simulation(const std::string& scenario_file);

/// The entry's key: the dataset cache's (the seed and the bytes of the scenario, its scene, the scene's
/// files and the .cfg) with the simulator's build in place of the program's: the size and modification time
/// of libmrio_sim.a and libmrio_estimator.a, which every test executable links.
std::string cache_key(const std::string& scenario_file);

/// The frames' part of an entry under `key`: what the dataset does not hold (each detection's true position
/// and range, the ray counts), written through a temporary file renamed into place.
void write_frames(const std::string& path, const std::string& key, const sim::SimulationResult& r);
/// Fills r.frames from `path` and the scans of r.dataset (read first); false for no file, another key, a
/// damaged file or one that does not fit the dataset's scans.
bool read_frames(const std::string& path, const std::string& key, sim::SimulationResult& r);

}  // namespace mrio::test
