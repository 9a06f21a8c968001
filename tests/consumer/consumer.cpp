// A user's program against the installed library: reads a dataset, streams it through the pipeline scan
// by scan (IMU first on equal stamps, as `mrio run` does), writes the estimate as TUM and prints its
// score against the dataset's ground truth.
//
// usage: consumer DATASET_DIR VARIANT OUT.tum
#include <cstdio>
#include <exception>
#include <string>

#include "estimator/dataset.hpp"
#include "estimator/evaluation.hpp"
#include "estimator/pipeline.hpp"
#include "estimator/runner.hpp"
#include "estimator/trajectory.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: consumer DATASET_DIR VARIANT OUT.tum\n");
    return 2;
  }
  try {
    const mrio::Dataset ds = mrio::read_dataset(argv[1]);
    mrio::OdometryPipeline pipe(mrio::config_for(ds, argv[2]));
    mrio::Trajectory estimate;
    auto keep = [&](const std::vector<mrio::PoseEstimate>& poses) {
      for (const auto& p : poses) estimate.push_back(mrio::StampedPose::from_isometry(p.t, p.T_world_body));
    };
    std::size_t i = 0, k = 0;
    while (i < ds.imu.size() || k < ds.radar.size()) {
      if (k >= ds.radar.size() || (i < ds.imu.size() && ds.imu[i].t <= ds.radar[k].t)) {
        pipe.feed_imu(ds.imu[i++]);
      } else {
        keep(pipe.feed_radar(ds.radar[k++]));
      }
    }
    keep(pipe.flush());
    mrio::write_tum(argv[3], estimate);
    std::printf("poses %zu\n", estimate.size());
    if (ds.groundtruth) {
      const mrio::EvalResult e = mrio::evaluate(*ds.groundtruth, estimate, mrio::EvalConfig{});
      std::printf("ate_rmse_m %.6f\n", e.ate_trans_m.rmse);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}
