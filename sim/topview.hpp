#pragma once
/// A top-view picture of a simulated run: scene outline, ground-truth path, and a few frames of detections
/// coloured by their source kind.

#include <string>
#include <vector>

#include "estimator/dataset.hpp"
#include "sim/scene.hpp"

namespace mrio::sim {

/// Draws the picture and writes it as PNG. `frames` picks which scans to draw (indices into ds.radar).
/// Throws Error if the file cannot be written.
void write_topview_png(const std::string& path, const Scene& scene, const Dataset& ds, const std::vector<int>& frames);

}  // namespace mrio::sim
