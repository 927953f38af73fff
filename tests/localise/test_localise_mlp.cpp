#include <cmath>
#include <random>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cgpip/localise/mlp.hpp"

using cgpip::localise::Mlp;
using cgpip::localise::MlpSettings;

namespace {

struct Data {
  Eigen::MatrixXd x;  // one sample per column
  Eigen::VectorXd t;
};

template <class F>
Data make_data(int inputs, int count, unsigned seed, F f) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Data d{Eigen::MatrixXd(inputs, count), Eigen::VectorXd(count)};
  for (int c = 0; c < count; ++c) {
    for (int i = 0; i < inputs; ++i) d.x(i, c) = u(rng);
    d.t(c) = f(d.x.col(c));
  }
  return d;
}

double rms_error(const Mlp& net, const Data& d) {
  double sum = 0;
  for (Eigen::Index c = 0; c < d.x.cols(); ++c) sum += std::pow(net.predict(d.x.col(c)) - d.t(c), 2);
  return std::sqrt(sum / double(d.x.cols()));
}

double sines(const Eigen::VectorXd& x) {
  return 0.3 * (std::sin(2 * x(0)) + std::sin(3 * x(1)) + std::cos(1.5 * x(2)) - 0.5);
}

// Eqs. 3.13 and 3.14 written out with plain loops: the reference the Eigen code is checked against.
double reference_error(const Eigen::MatrixXd& w, const Eigen::VectorXd& b, const Eigen::VectorXd& wo, double bo,
                       const Eigen::VectorXd& x, double t) {
  double u_out = bo;
  for (int h = 0; h < w.rows(); ++h) {
    double u = b(h);
    for (int i = 0; i < w.cols(); ++i) u += w(h, i) * x(i);
    u_out += wo(h) / (1 + std::exp(-u));
  }
  const double y = 1 / (1 + std::exp(-u_out));
  const double d = y - (t + 1) / 2;
  return 0.5 * d * d;
}

}  // namespace

TEST_CASE("localise mlp: the gradient agrees with central finite differences of an independent forward pass") {
  const Mlp net(3, 2, 42);
  Eigen::VectorXd x(3);
  x << 0.3, -0.7, 0.9;
  const double t = 0.4;
  const auto g = net.gradient(x, t);
  REQUIRE(net.error(x, t) == Approx(reference_error(net.w_hidden(), net.b_hidden(), net.w_out(), net.b_out(), x, t)));

  const double eps = 1e-6;
  auto numeric = [&](auto perturb) {
    Eigen::MatrixXd w = net.w_hidden();
    Eigen::VectorXd b = net.b_hidden(), wo = net.w_out();
    double bo = net.b_out();
    perturb(w, b, wo, bo, eps);
    const double up = reference_error(w, b, wo, bo, x, t);
    perturb(w, b, wo, bo, -2 * eps);
    const double down = reference_error(w, b, wo, bo, x, t);
    return (up - down) / (2 * eps);
  };
  for (int h = 0; h < 2; ++h) {
    for (int i = 0; i < 3; ++i)
      CHECK(g.w_hidden(h, i) ==
            Approx(numeric([&](auto& w, auto&, auto&, auto&, double e) { w(h, i) += e; })).margin(1e-10));
    CHECK(g.b_hidden(h) == Approx(numeric([&](auto&, auto& b, auto&, auto&, double e) { b(h) += e; })).margin(1e-10));
    CHECK(g.w_out(h) == Approx(numeric([&](auto&, auto&, auto& wo, auto&, double e) { wo(h) += e; })).margin(1e-10));
  }
  CHECK(g.b_out == Approx(numeric([&](auto&, auto&, auto&, double& bo, double e) { bo += e; })).margin(1e-10));
}

TEST_CASE("localise mlp: two online epochs on one sample are plain back-propagation with momentum") {
  Mlp net(2, 3, 5);
  const Mlp start = net;
  Eigen::MatrixXd x(2, 1);
  x << 0.5, -0.25;
  Eigen::VectorXd t(1);
  t << 0.6;
  MlpSettings s;
  s.max_epochs = 2;
  s.convergence_window = 0;
  const auto report = net.train(x, t, s);
  REQUIRE(report.epochs == 2);
  REQUIRE(report.best_epoch == 2);  // one sample: each step lowers its error

  // dw(1) = -eta g(w0); dw(2) = -eta g(w1) + alpha dw(1)
  const auto g0 = start.gradient(x.col(0), t(0));
  Mlp after_one = start;
  after_one.set_weights(start.w_hidden() - s.learning_rate * g0.w_hidden,
                        start.b_hidden() - s.learning_rate * g0.b_hidden, start.w_out() - s.learning_rate * g0.w_out,
                        start.b_out() - s.learning_rate * g0.b_out);
  const auto g1 = after_one.gradient(x.col(0), t(0));
  const double eta = s.learning_rate, alpha = s.momentum;
  const Eigen::MatrixXd w = after_one.w_hidden() - eta * g1.w_hidden - alpha * eta * g0.w_hidden;
  const Eigen::VectorXd wo = after_one.w_out() - eta * g1.w_out - alpha * eta * g0.w_out;
  const double bo = after_one.b_out() - eta * g1.b_out - alpha * eta * g0.b_out;
  CHECK((net.w_hidden() - w).cwiseAbs().maxCoeff() < 1e-14);
  CHECK((net.w_out() - wo).cwiseAbs().maxCoeff() < 1e-14);
  CHECK(net.b_out() == Approx(bo).epsilon(1e-14));
  CHECK(net.error(x.col(0), t(0)) < start.error(x.col(0), t(0)));
}

TEST_CASE("localise mlp: learns a sum of sines of three inputs") {
  const Data train = make_data(3, 400, 1, sines), test = make_data(3, 200, 2, sines);
  Mlp net(3, 10, 3);
  const double before = rms_error(net, test);
  MlpSettings s;
  s.max_epochs = 400;
  net.train(train.x, train.t, s);
  const double after = rms_error(net, test);
  INFO("test RMS before " << before << ", after " << after);
  CHECK(after < 0.03);  // the targets span about 1.7
  CHECK(after < before / 10);
}

TEST_CASE("localise mlp: learns a linear function of 13 inputs") {
  Eigen::VectorXd a(13);
  for (int i = 0; i < 13; ++i) a(i) = 0.12 * std::cos(1.0 + i);  // sum |a| < 1: targets stay inside (-1, 1)
  auto linear = [&](const Eigen::VectorXd& x) { return 0.6 * a.dot(x); };
  const Data train = make_data(13, 500, 4, linear), test = make_data(13, 200, 5, linear);
  Mlp net(13, 10, 6);
  MlpSettings s;
  s.max_epochs = 300;
  net.train(train.x, train.t, s);
  const double rms = rms_error(net, test);
  INFO("test RMS " << rms);
  CHECK(rms < 0.01);
}

TEST_CASE("localise mlp: the held-out error falls as the epochs go by, and training stops on convergence") {
  const Data train = make_data(3, 300, 7, sines), test = make_data(3, 200, 8, sines);
  Mlp net(3, 10, 9);
  MlpSettings s;
  s.max_epochs = 200;
  s.convergence_window = 0;
  std::vector<double> held_out;
  const auto report =
      net.train(train.x, train.t, s, [&](int, const Mlp& m) { held_out.push_back(rms_error(m, test)); });
  REQUIRE(held_out.size() == 200);
  CHECK(report.train_error.size() == 200);
  CHECK(held_out[9] < held_out[0]);
  CHECK(held_out[49] < held_out[9]);
  CHECK(held_out[199] < held_out[49]);
  CHECK(report.train_error.back() < report.train_error.front() / 5);

  // The same data, with early stopping allowed: a loose tolerance stops it well before the backstop.
  Mlp again(3, 10, 9);
  s.max_epochs = 5000;
  s.convergence_window = 50;
  s.convergence_tolerance = 0.05;
  const auto stopped = again.train(train.x, train.t, s);
  CHECK(stopped.converged);
  CHECK(stopped.epochs < 5000);
  CHECK(stopped.best_epoch <= stopped.epochs);
}

TEST_CASE("localise mlp: the same seed gives identical weights, another seed other weights") {
  const Data d = make_data(3, 100, 10, sines);
  MlpSettings s;
  s.max_epochs = 20;
  s.seed = 77;
  Mlp a(3, 10, 11), b(3, 10, 11), c(3, 10, 11);
  REQUIRE(a == b);
  a.train(d.x, d.t, s);
  b.train(d.x, d.t, s);
  CHECK(a == b);
  s.seed = 78;  // same initial weights, other sample order
  c.train(d.x, d.t, s);
  CHECK_FALSE(a == c);
  CHECK_FALSE(Mlp(3, 10, 11) == Mlp(3, 10, 12));
}

TEST_CASE("localise mlp: JSON keeps every weight exactly and refuses malformed nets") {
  const Mlp net(4, 3, 13);
  const Mlp back = cgpip::localise::mlp_from_json(nlohmann::json::parse(cgpip::localise::to_json(net).dump()));
  CHECK(back == net);

  nlohmann::json j = cgpip::localise::to_json(net);
  j["w_out"].erase(0);
  CHECK_THROWS_WITH(cgpip::localise::mlp_from_json(j), Catch::Contains("w_out"));
  j = cgpip::localise::to_json(net);
  j["w_hidden"][1][2] = "x";
  CHECK_THROWS_WITH(cgpip::localise::mlp_from_json(j), Catch::Contains("w_hidden[1]"));
  j = cgpip::localise::to_json(net);
  j.erase("b_out");
  CHECK_THROWS_WITH(cgpip::localise::mlp_from_json(j), Catch::Contains("b_out"));
}

TEST_CASE("localise mlp: refuses bad shapes and settings") {
  Mlp net(3, 2, 1);
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(4, 5);
  Eigen::VectorXd t = Eigen::VectorXd::Zero(5);
  MlpSettings s;
  CHECK_THROWS_AS(net.train(x, t, s), std::invalid_argument);
  x = Eigen::MatrixXd::Zero(3, 5);
  x(1, 1) = std::nan("");
  CHECK_THROWS_AS(net.train(x, t, s), std::invalid_argument);
  x(1, 1) = 0;
  s.momentum = 1.0;
  CHECK_THROWS_AS(net.train(x, t, s), std::invalid_argument);
  CHECK_THROWS_AS(net.output(Eigen::VectorXd::Zero(2)), std::invalid_argument);
  CHECK_THROWS_AS(Mlp(0, 3, 1), std::invalid_argument);
}
