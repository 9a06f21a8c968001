#include "estimator/lstm_motion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>

#include "estimator/error.hpp"

namespace mrio {

namespace {

constexpr char kMagic[8] = {'M', 'R', 'I', 'O', 'L', 'S', 'T', 'M'};
constexpr std::uint32_t kVersion = 1;

double sigmoid(double x) {
  return 1.0 / (1.0 + std::exp(-x));
}

/// Runs one direction over the sequence (in the given order); returns the final hidden state.
Eigen::VectorXd run_direction(const LstmDirection& d, const std::vector<Eigen::VectorXd>& xs, int H, bool reverse) {
  Eigen::VectorXd h = Eigen::VectorXd::Zero(H), c = Eigen::VectorXd::Zero(H);
  const int n = static_cast<int>(xs.size());
  for (int k = 0; k < n; ++k) {
    const Eigen::VectorXd& x = xs[static_cast<std::size_t>(reverse ? n - 1 - k : k)];
    const Eigen::VectorXd z = d.w_ih * x + d.w_hh * h + d.b;
    for (int j = 0; j < H; ++j) {
      const double i = sigmoid(z[j]), f = sigmoid(z[H + j]), g = std::tanh(z[2 * H + j]), o = sigmoid(z[3 * H + j]);
      c[j] = f * c[j] + i * g;
      h[j] = o * std::tanh(c[j]);
    }
  }
  return h;
}

/// The batch-normalised final states of both directions and the normalised velocity input through the linear
/// head, de-normalised.
Eigen::VectorXd head_output(const LstmMotionNet& m, const Eigen::VectorXd& h_forward, const Eigen::VectorXd& h_backward,
                            const Eigen::VectorXd& extra) {
  Eigen::VectorXd feat(2 * m.hidden + m.extra_dim);
  feat.head(m.hidden) = h_forward;
  feat.segment(m.hidden, m.hidden) = h_backward;
  feat.head(2 * m.hidden) = (feat.head(2 * m.hidden) - m.bn_mean)
                                .cwiseQuotient((m.bn_var.array() + m.bn_eps).sqrt().matrix())
                                .cwiseProduct(m.bn_gamma) +
                            m.bn_beta;
  feat.tail(m.extra_dim) = (extra - m.extra_mean).cwiseQuotient(m.extra_std);
  const Eigen::VectorXd y = m.head_w * feat + m.head_b;
  return y.cwiseProduct(m.out_std) + m.out_mean;
}

/// Little-endian writer/reader of the blocks, with an FNV-1a checksum over every byte.
struct Writer {
  std::string bytes;
  void u32(std::uint32_t v) {
    for (int k = 0; k < 4; ++k) bytes.push_back(static_cast<char>((v >> (8 * k)) & 0xFF));
  }
  void f32(double v) {
    const float f = static_cast<float>(v);
    std::uint32_t u;
    std::memcpy(&u, &f, 4);
    u32(u);
  }
  void block(const Eigen::MatrixXd& m) {
    u32(static_cast<std::uint32_t>(m.size()));
    for (int j = 0; j < m.cols(); ++j)  // column-major, as Eigen stores it
      for (int i = 0; i < m.rows(); ++i) f32(m(i, j));
  }
};

std::uint32_t fnv1a(const char* p, std::size_t n) {
  std::uint32_t h = 2166136261u;
  for (std::size_t i = 0; i < n; ++i) h = (h ^ static_cast<unsigned char>(p[i])) * 16777619u;
  return h;
}

struct Reader {
  const std::string& path;
  const std::string& bytes;
  std::size_t at = 0;
  std::uint32_t u32() {
    if (at + 4 > bytes.size())
      throw Error(path + ": truncated at byte " + std::to_string(at) + " (file has " + std::to_string(bytes.size()) +
                  ")");
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k) v |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + k])) << (8 * k);
    at += 4;
    return v;
  }
  double f32() {
    const std::uint32_t u = u32();
    float f;
    std::memcpy(&f, &u, 4);
    return f;
  }
  Eigen::MatrixXd block(const char* name, int rows, int cols) {
    const std::size_t start = at;
    const std::uint32_t n = u32();
    // In 64 bits: the header's sizes multiply past int's range on a crafted file.
    const std::uint64_t want = static_cast<std::uint64_t>(rows) * static_cast<std::uint64_t>(cols);
    if (n != want)
      throw Error(path + ": block '" + name + "' at byte " + std::to_string(start) + " holds " + std::to_string(n) +
                  " values, the header implies " + std::to_string(rows) + " x " + std::to_string(cols));
    const std::size_t remain = bytes.size() >= at + 4 ? bytes.size() - 4 - at : 0;  // before the checksum
    if (4 * want > remain)  // no allocation for values the file does not hold
      throw Error(path + ": block '" + name + "' at byte " + std::to_string(start) + " needs " + std::to_string(4 * want) +
                  " bytes, " + std::to_string(remain) + " remain (truncated)");
    Eigen::MatrixXd m(rows, cols);
    for (int j = 0; j < cols; ++j)
      for (int i = 0; i < rows; ++i) m(i, j) = f32();
    return m;
  }
};

void check_finite(const std::string& name, const char* what, const Eigen::MatrixXd& m) {
  if (!m.allFinite()) throw Error(name + ": block '" + std::string(what) + "' holds a non-finite value");
}

}  // namespace

Eigen::VectorXd LstmMotionNet::predict(const std::vector<Eigen::VectorXd>& xs, const Eigen::VectorXd& extra) const {
  std::vector<Eigen::VectorXd> nx;
  nx.reserve(xs.size());
  for (const auto& x : xs) nx.push_back((x - in_mean).cwiseQuotient(in_std));
  return head_output(*this, run_direction(forward, nx, hidden, false), run_direction(backward, nx, hidden, true),
                     extra);
}

LstmInference::LstmInference(LstmMotionNet net) : net_(std::move(net)) {
  auto compile = [](const LstmDirection& d) {
    return Direction{d.w_ih.cast<float>(), d.w_hh.cast<float>(), d.b.cast<float>()};
  };
  forward_ = compile(net_.forward);
  backward_ = compile(net_.backward);
  in_mean_ = net_.in_mean.cast<float>();
  in_std_inv_ = net_.in_std.cwiseInverse().cast<float>();
}

Eigen::VectorXf LstmInference::run(const Direction& d, const Eigen::MatrixXf& x, bool reverse) const {
  const Eigen::Index H = net_.hidden, n = x.cols();
  const Eigen::MatrixXf input_terms = (d.w_ih * x).colwise() + d.b;  // 4H x n: every step's at once
  Eigen::VectorXf h = Eigen::VectorXf::Zero(H), z(4 * H);
  Eigen::ArrayXf c = Eigen::ArrayXf::Zero(H), gates(4 * H), g(H);
  for (Eigen::Index k = 0; k < n; ++k) {
    z.noalias() = d.w_hh * h;
    z += input_terms.col(reverse ? n - 1 - k : k);
    gates = z.array().logistic();  // i, f, (g's slot unused), o
    g = z.segment(2 * H, H).array().tanh();
    c = gates.segment(H, H) * c + gates.head(H) * g;
    h = (gates.tail(H) * c.tanh()).matrix();
  }
  return h;
}

Eigen::VectorXd LstmInference::predict(const std::vector<Eigen::VectorXd>& xs, const Eigen::VectorXd& extra) const {
  const LstmMotionNet& m = net_;
  Eigen::MatrixXf x(m.input_dim, static_cast<Eigen::Index>(xs.size()));
  for (std::size_t k = 0; k < xs.size(); ++k)
    x.col(static_cast<Eigen::Index>(k)) = (xs[k].cast<float>() - in_mean_).cwiseProduct(in_std_inv_);
  return head_output(m, run(forward_, x, false).cast<double>(), run(backward_, x, true).cast<double>(), extra);
}

std::size_t LstmMotionNet::parameters() const {
  auto n = [](const LstmDirection& d) { return d.w_ih.size() + d.w_hh.size() + d.b.size(); };
  return static_cast<std::size_t>(n(forward) + n(backward) + 2 * bn_gamma.size() + head_w.size() + head_b.size());
}

void LstmMotionNet::validate(const std::string& name) const {
  if (input_dim < 1 || hidden < 1 || window < 1 || extra_dim < 0 || output_dim < 3 || hidden > 4096 || window > 4096)
    throw Error(name + ": implausible sizes (input " + std::to_string(input_dim) + ", hidden " +
                std::to_string(hidden) + ", window " + std::to_string(window) + ", output " +
                std::to_string(output_dim) + ")");
  auto shape = [&](const char* what, const Eigen::MatrixXd& m, int r, int c) {
    if (m.rows() != r || m.cols() != c)
      throw Error(name + ": block '" + std::string(what) + "' is " + std::to_string(m.rows()) + " x " +
                  std::to_string(m.cols()) + ", expected " + std::to_string(r) + " x " + std::to_string(c));
    check_finite(name, what, m);
  };
  const int H = hidden, G = 4 * hidden;
  for (const auto* d : {&forward, &backward}) {
    shape("w_ih", d->w_ih, G, input_dim);
    shape("w_hh", d->w_hh, G, H);
    shape("b", d->b, G, 1);
  }
  for (const auto* v : {&bn_mean, &bn_var, &bn_gamma, &bn_beta}) shape("batch norm", *v, 2 * H, 1);
  if ((bn_var.array() < 0).any()) throw Error(name + ": negative batch-norm variance");
  shape("head_w", head_w, output_dim, 2 * H + extra_dim);
  shape("head_b", head_b, output_dim, 1);
  shape("in_mean", in_mean, input_dim, 1);
  shape("in_std", in_std, input_dim, 1);
  shape("extra_mean", extra_mean, extra_dim, 1);
  shape("extra_std", extra_std, extra_dim, 1);
  shape("out_mean", out_mean, output_dim, 1);
  shape("out_std", out_std, output_dim, 1);
  for (const auto* v : {&in_std, &extra_std, &out_std})
    if ((v->array() <= 0).any()) throw Error(name + ": a normalisation std is not positive");
  if (!(sample_period_s > 0) || !(interval_s > 0)) throw Error(name + ": sample period and interval must be positive");
}

void write_lstm_model(const std::string& path, const LstmMotionNet& n) {
  n.validate(path);
  Writer w;
  w.bytes.assign(kMagic, 8);
  w.u32(kVersion);
  for (int v : {n.input_dim, n.hidden, n.window, n.extra_dim, n.output_dim}) w.u32(static_cast<std::uint32_t>(v));
  w.f32(n.sample_period_s);
  w.f32(n.interval_s);
  w.f32(n.bn_eps);
  for (const auto* d : {&n.forward, &n.backward}) {
    w.block(d->w_ih);
    w.block(d->w_hh);
    w.block(d->b);
  }
  for (const auto* v : {&n.bn_mean, &n.bn_var, &n.bn_gamma, &n.bn_beta}) w.block(*v);
  w.block(n.head_w);
  w.block(n.head_b);
  for (const auto* v : {&n.in_mean, &n.in_std, &n.extra_mean, &n.extra_std, &n.out_mean, &n.out_std}) w.block(*v);
  w.u32(fnv1a(w.bytes.data(), w.bytes.size()));
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!(f << w.bytes)) throw Error(path + ": cannot write");
}

LstmMotionNet read_lstm_model(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error(path + ": cannot open the motion model");
  const std::string bytes{std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
  if (bytes.size() < 12 || std::memcmp(bytes.data(), kMagic, 8) != 0)
    throw Error(path + ": not a milli-rio motion model (no 'MRIOLSTM' magic)");
  const std::uint32_t stored = [&] {
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k)
      v |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[bytes.size() - 4 + k])) << (8 * k);
    return v;
  }();
  if (fnv1a(bytes.data(), bytes.size() - 4) != stored)
    throw Error(path + ": checksum mismatch (the file is corrupt or truncated)");
  Reader r{path, bytes, 8};
  const std::uint32_t version = r.u32();
  if (version != kVersion)
    throw Error(path + ": format version " + std::to_string(version) + ", this build reads " +
                std::to_string(kVersion));
  LstmMotionNet n;
  n.input_dim = static_cast<int>(r.u32());
  n.hidden = static_cast<int>(r.u32());
  n.window = static_cast<int>(r.u32());
  n.extra_dim = static_cast<int>(r.u32());
  n.output_dim = static_cast<int>(r.u32());
  if (n.input_dim < 1 || n.input_dim > 64 || n.hidden < 1 || n.hidden > 4096 || n.window < 1 || n.window > 4096 ||
      n.extra_dim < 0 ||
      n.extra_dim > 64 || n.output_dim < 3 || n.output_dim > 64)
    throw Error(path + ": implausible sizes in the header");
  n.sample_period_s = r.f32();
  n.interval_s = r.f32();
  n.bn_eps = r.f32();
  const int G = 4 * n.hidden, H2 = 2 * n.hidden;
  for (auto* d : {&n.forward, &n.backward}) {
    d->w_ih = r.block("w_ih", G, n.input_dim);
    d->w_hh = r.block("w_hh", G, n.hidden);
    d->b = r.block("b", G, 1);
  }
  n.bn_mean = r.block("bn_mean", H2, 1);
  n.bn_var = r.block("bn_var", H2, 1);
  n.bn_gamma = r.block("bn_gamma", H2, 1);
  n.bn_beta = r.block("bn_beta", H2, 1);
  n.head_w = r.block("head_w", n.output_dim, H2 + n.extra_dim);
  n.head_b = r.block("head_b", n.output_dim, 1);
  n.in_mean = r.block("in_mean", n.input_dim, 1);
  n.in_std = r.block("in_std", n.input_dim, 1);
  n.extra_mean = r.block("extra_mean", n.extra_dim, 1);
  n.extra_std = r.block("extra_std", n.extra_dim, 1);
  n.out_mean = r.block("out_mean", n.output_dim, 1);
  n.out_std = r.block("out_std", n.output_dim, 1);
  if (r.at + 4 != bytes.size())
    throw Error(path + ": " + std::to_string(bytes.size() - 4 - r.at) + " unexpected bytes after the last block");
  n.validate(path);
  return n;
}

std::vector<Eigen::VectorXd> imu_window(const std::vector<BodyImu>& imu, TimeNs t1, int window) {
  std::vector<Eigen::VectorXd> out;
  if (imu.empty()) return out;
  auto end = std::upper_bound(imu.begin(), imu.end(), t1, [](TimeNs t, const BodyImu& s) { return t < s.t; });
  if (end == imu.begin()) end = imu.begin() + 1;
  const auto n = static_cast<std::ptrdiff_t>(window);
  const auto begin = end - imu.begin() >= n ? end - n : imu.begin();
  for (auto it = begin; it != end; ++it) {
    Eigen::VectorXd x(6);
    x << it->gyro, it->accel;
    out.push_back(x);
  }
  while (static_cast<int>(out.size()) < window) out.insert(out.begin(), out.front());
  return out;
}

namespace {
LstmMotionNet validated(LstmMotionNet net) {
  net.validate("motion model");
  return net;
}
}  // namespace

LstmMotionModel::LstmMotionModel(LstmMotionNet net, double velocity_clamp_sigma)
    : inference_(validated(std::move(net))), clamp_sigma_(velocity_clamp_sigma) {
  const LstmMotionNet& n = inference_.net();
  if (n.input_dim != 6 || n.extra_dim != 3)
    throw Error("motion model: expects 6 IMU inputs and 3 velocity inputs, the file has " +
                std::to_string(n.input_dim) + " and " + std::to_string(n.extra_dim));
  // The velocity input enters the linear head only: y = W (v - mean) / std + ..., de-normalised by out_std.
  sensitivity_ = n.out_std.head<3>().asDiagonal() * n.head_w.block(0, 2 * n.hidden, 3, 3) *
                 n.extra_std.cwiseInverse().asDiagonal() / n.interval_s;
  for (int i = 0; i < 3; ++i)
    independent_[static_cast<std::size_t>(i)] = sensitivity_.row(i).norm() < kIndependentSensitivity;
}

std::optional<BodyVelocityObservation> LstmMotionModel::velocity_observation() const {
  if (!ready_ || dt_ <= 0.0 || !observes_velocity()) return std::nullopt;
  BodyVelocityObservation o;
  o.v_body = dp_body_ / dt_;
  o.axes = independent_;
  return o;
}

void LstmMotionModel::begin_step(const NavState& mean, const std::vector<BodyImu>& imu, TimeNs t0, TimeNs t1) {
  ready_ = false;
  if (imu.empty()) return;
  v_mean_body_ = mean.q_world_body.conjugate() * mean.v_world;
  // A velocity outside what the network was trained on (a diverging filter, a faster platform) is clamped to
  // clamp_sigma_ of the training distribution (4 by default; 1 where the Doppler measures the velocity): the
  // network extrapolates badly (its forward step was 8% short at 1.2 m/s, 3.7 sigma), and feeding it back makes
  // a divergence worse.
  const Eigen::VectorXd lo = net().extra_mean - clamp_sigma_ * net().extra_std,
                        hi = net().extra_mean + clamp_sigma_ * net().extra_std;
  const Eigen::VectorXd v_in = v_mean_body_.cwiseMax(lo).cwiseMin(hi);
  const Eigen::VectorXd y = inference_.predict(imu_window(imu, t1, net().window), v_in);
  // The network predicts over its training interval; scale to this one (frames can be missing).
  dt_ = ns_to_seconds(t1 - t0);
  dp_body_ = y.head<3>() * (dt_ / net().interval_s);
  // Past the clamp the network's output no longer follows the velocity, but each sigma point still moves by its
  // velocity's difference from the mean (propagate): the mean would then ignore the velocity state, and the
  // registration, which sees the mean's position, could no longer correct it. On the axes the network reads from
  // its velocity input the part beyond the clamp moves at constant velocity (a 1.2 m/s corridor run's forward
  // velocity reached 2.5 m/s without it, and the position ran 0.7 m past a stop).
  for (int i = 0; i < 3; ++i)
    if (!independent_[static_cast<std::size_t>(i)]) dp_body_[i] += (v_mean_body_[i] - v_in[i]) * dt_;
  ready_ = dp_body_.allFinite();
}

NavState LstmMotionModel::propagate(const NavState& x, const std::vector<BodyImu>& imu, TimeNs t0, TimeNs t1) const {
  NavState y = x;
  y.q_world_body = integrate_gyro(x.q_world_body, x.b_g, imu, t0, t1);
  const double dt = ns_to_seconds(t1 - t0);
  if (!ready_) {  // no IMU yet: constant velocity
    y.p_world = x.p_world + x.v_world * dt;
    return y;
  }
  const Eigen::Vector3d v_body = x.q_world_body.conjugate() * x.v_world;
  y.p_world = x.p_world + x.q_world_body * (dp_body_ + (v_body - v_mean_body_) * dt);
  return y;
}

}  // namespace mrio
