#pragma once
/// evo's result archive: the zip that `evo_ape REF EST --save_results R.zip` writes and `evo_res` reads
/// (evo/tools/file_interface.py save_res_file, evo/main_ape.py), so that evo users compare our runs with
/// theirs: info.json (title, ref_name, est_name, label), stats.json (rmse, mean, median, std, min, max,
/// sse of the translational APE [m]), error_array.npy, timestamps.npy, seconds_from_start.npy,
/// distances_from_start.npy, distances.npy, alignment_transformation_sim3.npy (when aligned), and the
/// synchronised reference and the aligned estimate as TUM.

#include <string>

#include "estimator/evaluation.hpp"
#include "estimator/trajectory.hpp"

namespace mrio {

/// Writes the archive of the translational APE of `estimate` against `reference` under `config` (its
/// association and alignment; evo's --align is se3, --correct_scale sim3, --align_origin origin). The
/// names label the run as evo's file arguments do; the trajectories are stored under their base names.
/// Throws Error when the file cannot be written or evaluate() refuses.
void write_evo_ape_archive(const std::string& path, const Trajectory& reference, const Trajectory& estimate,
                           const EvalConfig& config, const std::string& ref_name, const std::string& est_name);
/// The same from pairs and their scores already computed (align_pairs(), evaluate_pairs()), so that a caller
/// that prints the scores too associates and aligns once.
void write_evo_ape_archive(const std::string& path, const AlignedPairs& pairs, const EvalResult& result,
                           const std::string& ref_name, const std::string& est_name);

/// The bytes of a .npy file (format 1.0) of float64 values, little-endian, C order, with this shape.
std::string npy_float64(const std::vector<double>& values, const std::vector<std::size_t>& shape);

/// The bytes of a zip archive holding these (name, bytes) entries uncompressed, in this order, stamped
/// 1980-01-01 00:00 (deterministic: same entries, same bytes).
std::string zip_store(const std::vector<std::pair<std::string, std::string>>& entries);

}  // namespace mrio
