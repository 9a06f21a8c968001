#pragma once
/// Point association between consecutive radar scans as in Milli-RIO: a score matrix
/// D_ij = 1 / (1 + |p_i - q_j|^2), zeroed where the gating policy rejects the pair, an optimal assignment
/// maximising the total score, and the score threshold d_tau.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "estimator/types.hpp"

namespace mrio {

/// Every parameter of the association (the policy phi and the threshold).
struct AssociationConfig {
  double max_value_m2 = 0.25;        ///< MaxValue: reject pairs with squared distance above this [m^2]
  bool forward_only = true;          ///< reject pairs whose longitudinal change has the wrong sign for forward motion
  double forward_margin_m = 0.05;    ///< tolerance of that sign test [m]
  double max_lateral_m2 = 0.09;      ///< MaxLateral: reject pairs with squared lateral (y) change above this [m^2]
  double min_intensity_db = 10.0;    ///< MinIntensity: reject points weaker than this SNR [dB]
  double d_tau = 0.6;                ///< keep assigned pairs with score above this (1 / (1 + d^2))
  bool use_predicted_motion = true;  ///< gate on the previous scan moved by the predicted motion

  /// The same policy with its distance gates (MaxValue, MaxLateral, the forward margin) k times wider.
  AssociationConfig with_gates_widened(double k) const;
};

/// One accepted pair: index into the previous scan, index into the current scan, and its score.
struct AssociationMatch {
  int previous = -1;
  int current = -1;
  double score = 0.0;
};

/// The outcome for one scan pair.
struct AssociationResult {
  std::vector<AssociationMatch> matches;
  int gated_pairs = 0;  ///< pairs the policy let through (before the assignment)
};

/// Associates the previous scan's points with the current scan's (both in their radar frames).
/// T_curr_prev is the predicted motion (maps previous-frame coordinates into the current frame); it is used
/// when config.use_predicted_motion, else the scans are compared as they are (the paper's form).
AssociationResult associate_scans(const RadarScan& previous, const RadarScan& current, const AssociationConfig& config,
                                  const Eigen::Isometry3d& T_curr_prev = Eigen::Isometry3d::Identity());

}  // namespace mrio
