#include "tools/motion_train/trainer.hpp"

#include <torch/torch.h>

#include <chrono>
#include <cmath>

#include "estimator/error.hpp"

namespace mrio::motion_train {

namespace {

struct NetImpl : torch::nn::Module {
  NetImpl(int hidden, double dropout)
      : lstm(register_module("lstm",
                             torch::nn::LSTM(torch::nn::LSTMOptions(6, hidden).batch_first(true).bidirectional(true)))),
        bn(register_module("bn", torch::nn::BatchNorm1d(2 * hidden))),
        drop(register_module("drop", torch::nn::Dropout(dropout))),
        head(register_module("head", torch::nn::Linear(2 * hidden + 3, 6))) {}
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& e) {
    const auto out = lstm->forward(x);
    const torch::Tensor h_n = std::get<0>(std::get<1>(out));  // [2, B, H]: forward final, backward final
    torch::Tensor f = torch::cat({h_n[0], h_n[1]}, 1);
    f = drop->forward(bn->forward(f));
    return head->forward(torch::cat({f, e}, 1));
  }
  torch::nn::LSTM lstm;
  torch::nn::BatchNorm1d bn;
  torch::nn::Dropout drop;
  torch::nn::Linear head;
};
TORCH_MODULE(Net);

Eigen::MatrixXd to_eigen(const torch::Tensor& t) {
  const torch::Tensor c = t.detach().to(torch::kDouble).contiguous();
  const int rows = static_cast<int>(c.size(0)), cols = c.dim() > 1 ? static_cast<int>(c.size(1)) : 1;
  Eigen::MatrixXd m(rows, cols);
  const double* p = c.data_ptr<double>();
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) m(i, j) = p[i * cols + j];
  return m;
}

torch::Tensor from_eigen(const Eigen::MatrixXd& m) {
  torch::Tensor t = torch::empty({m.rows(), m.cols()}, torch::kFloat);
  float* p = t.data_ptr<float>();
  for (int i = 0; i < m.rows(); ++i)
    for (int j = 0; j < m.cols(); ++j) p[i * m.cols() + j] = static_cast<float>(m(i, j));
  return m.cols() == 1 ? t.squeeze(1) : t;
}

/// Mean and std of each of `dim` columns of a row-major block.
void moments(const std::vector<float>& v, int dim, Eigen::VectorXd& mean, Eigen::VectorXd& std) {
  mean = Eigen::VectorXd::Zero(dim), std = Eigen::VectorXd::Zero(dim);
  const std::size_t n = v.size() / static_cast<std::size_t>(dim);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < dim; ++k) mean[k] += v[i * dim + k];
  mean /= static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < dim; ++k) std[k] += std::pow(v[i * dim + k] - mean[k], 2);
  std = (std / static_cast<double>(n)).cwiseSqrt().cwiseMax(1e-6);
}

torch::Tensor normalised(const std::vector<float>& v, const std::vector<long>& shape, const Eigen::VectorXd& mean,
                         const Eigen::VectorXd& std) {
  torch::Tensor t = torch::from_blob(const_cast<float*>(v.data()), shape, torch::kFloat).clone();
  const int d = static_cast<int>(mean.size());
  torch::Tensor m = torch::empty({d}), s = torch::empty({d});
  for (int k = 0; k < d; ++k) m[k] = mean[k], s[k] = std[k];
  return (t - m) / s;
}

/// Copies the module's weights into the estimator's network description.
void export_weights(Net& net, LstmMotionNet& n) {
  auto p = net->lstm->named_parameters();
  auto dir = [&](const std::string& sfx, LstmDirection& d) {
    d.w_ih = to_eigen(p["weight_ih_l0" + sfx]);
    d.w_hh = to_eigen(p["weight_hh_l0" + sfx]);
    d.b = to_eigen(p["bias_ih_l0" + sfx] + p["bias_hh_l0" + sfx]);
  };
  dir("", n.forward);
  dir("_reverse", n.backward);
  n.bn_mean = to_eigen(net->bn->running_mean);
  n.bn_var = to_eigen(net->bn->running_var);
  n.bn_gamma = to_eigen(net->bn->weight);
  n.bn_beta = to_eigen(net->bn->bias);
  n.bn_eps = net->bn->options.eps();
  n.head_w = to_eigen(net->head->weight);
  n.head_b = to_eigen(net->head->bias);
}

/// The reverse: a module holding `n`'s weights.
Net import_weights(const LstmMotionNet& n) {
  Net net(n.hidden, 0.0);
  torch::NoGradGuard ng;
  auto p = net->lstm->named_parameters();
  auto dir = [&](const std::string& sfx, const LstmDirection& d) {
    p["weight_ih_l0" + sfx].copy_(from_eigen(d.w_ih));
    p["weight_hh_l0" + sfx].copy_(from_eigen(d.w_hh));
    p["bias_ih_l0" + sfx].copy_(from_eigen(d.b));
    p["bias_hh_l0" + sfx].zero_();
  };
  dir("", n.forward);
  dir("_reverse", n.backward);
  net->bn->running_mean.copy_(from_eigen(n.bn_mean));
  net->bn->running_var.copy_(from_eigen(n.bn_var));
  net->bn->weight.copy_(from_eigen(n.bn_gamma));
  net->bn->bias.copy_(from_eigen(n.bn_beta));
  net->head->weight.copy_(from_eigen(n.head_w));
  net->head->bias.copy_(from_eigen(n.head_b));
  net->eval();
  return net;
}

}  // namespace

TrainResult train(const Samples& tr, const Samples& va, const SampleConfig& sc, const TrainConfig& c,
                  const std::function<void(const EpochReport&)>& progress) {
  if (tr.n == 0 || va.n == 0) throw Error("train-motion: no training or no validation samples");
  torch::manual_seed(c.seed);
  torch::set_num_threads(c.threads);
  TrainResult out;
  LstmMotionNet& n = out.net;
  n.hidden = c.hidden;
  n.window = tr.window;
  n.interval_s = sc.interval_s;
  n.sample_period_s = 0.005;
  moments(tr.x, 6, n.in_mean, n.in_std);
  moments(tr.extra, 3, n.extra_mean, n.extra_std);
  moments(tr.y, 6, n.out_mean, n.out_std);
  const long W = tr.window;
  auto tensors = [&](const Samples& s) {
    const long N = static_cast<long>(s.n);
    return std::tuple{normalised(s.x, {N, W, 6}, n.in_mean, n.in_std),
                      normalised(s.extra, {N, 3}, n.extra_mean, n.extra_std),
                      normalised(s.y, {N, 6}, n.out_mean, n.out_std)};
  };
  const auto [xt, et, yt] = tensors(tr);
  const auto [xv, ev, yv] = tensors(va);
  Net net(c.hidden, c.dropout);
  torch::optim::Adam opt(net->parameters(), torch::optim::AdamOptions(c.learning_rate));
  const auto start = std::chrono::steady_clock::now();
  int since_best = 0;
  out.best_val_loss = std::numeric_limits<double>::infinity();
  const long N = xt.size(0);
  for (int epoch = 1; epoch <= c.epochs; ++epoch) {
    const auto t0 = std::chrono::steady_clock::now();
    net->train();
    const torch::Tensor perm = torch::randperm(N, torch::kLong);
    double sum = 0;
    long batches = 0;
    for (long b = 0; b + 1 < N; b += c.batch) {
      const torch::Tensor idx = perm.slice(0, b, std::min(N, b + c.batch));
      if (idx.size(0) < 2) break;  // batch norm needs two
      opt.zero_grad();
      const torch::Tensor loss =
          torch::mse_loss(net->forward(xt.index_select(0, idx), et.index_select(0, idx)), yt.index_select(0, idx));
      loss.backward();
      opt.step();
      sum += loss.item<double>();
      ++batches;
    }
    net->eval();
    double val = 0;
    {
      torch::NoGradGuard ng;
      val = torch::mse_loss(net->forward(xv, ev), yv).item<double>();
    }
    EpochReport r;
    r.epoch = epoch;
    r.train_loss = sum / std::max(1L, batches);
    r.val_loss = val;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    r.eta_s = elapsed / epoch * (c.epochs - epoch);
    if (val < out.best_val_loss) {
      out.best_val_loss = val;
      r.best = true;
      since_best = 0;
      export_weights(net, n);
    } else {
      ++since_best;
    }
    out.epochs.push_back(r);
    if (progress) progress(r);
    if (since_best >= c.patience) {
      out.stop_reason = "early stop: no better validation loss for " + std::to_string(c.patience) + " epochs";
      break;
    }
    if (elapsed > 60.0 * c.max_minutes) {
      out.stop_reason = "time limit";
      break;
    }
    if (epoch == c.epochs) out.stop_reason = "all epochs";
  }
  n.validate("trained model");
  return out;
}

std::vector<float> torch_forward(const LstmMotionNet& n, const Samples& s) {
  Net net = import_weights(n);
  torch::NoGradGuard ng;
  const long N = static_cast<long>(s.n), W = s.window;
  const torch::Tensor y = net->forward(normalised(s.x, {N, W, 6}, n.in_mean, n.in_std),
                                       normalised(s.extra, {N, 3}, n.extra_mean, n.extra_std))
                              .contiguous();
  return std::vector<float>(y.data_ptr<float>(), y.data_ptr<float>() + y.numel());
}

}  // namespace mrio::motion_train
