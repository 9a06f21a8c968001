#pragma once
/// Rendering of evaluation results: the JSON of `mrio eval --json` and the paper-style table.

#include <nlohmann/json.hpp>
#include <string>

#include "estimator/evaluation.hpp"

namespace mrio::cli {

/// {"count", "rmse", "mean", "median", "std", "min", "max"}.
nlohmann::json stats_json(const ErrorStats& s);
/// The whole `mrio eval --json` object.
nlohmann::json eval_json(const EvalResult& r);
/// The readable table (translation in cm, rotation in deg, RPE in % and deg/m).
std::string eval_table(const EvalResult& r);

}  // namespace mrio::cli
