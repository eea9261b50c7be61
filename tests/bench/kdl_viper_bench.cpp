// The same Viper S850 model in orocos-kdl, beside ours in one run so the ratio is
// measured, not quoted. KDL's IK is its numeric Newton–Raphson solver (no closed form).
#include <benchmark/benchmark.h>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <random>
#include <vector>

#include "tests/support/test_data.hpp"

namespace isc {
namespace {

constexpr std::size_t kSamples = 256;

KDL::Chain viperChain() {
  const ViperModel m = test::viper850();
  KDL::Chain chain;
  for (int i = 0; i < 6; ++i) {
    const DhRow& r = m.dh(i);

    // Joint offset is added to q by KDL's Joint; Frame::DH(a, alpha, d, 0) is the rest of the row.
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ, 1.0, r.theta_offset),
                                  KDL::Frame::DH(r.a, r.alpha, r.d, 0.0)));
  }
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), KDL::Frame(KDL::Vector(0, 0, m.flangeOffset()))));
  return chain;
}

struct KdlFixture {
  KDL::Chain chain = viperChain();
  std::vector<KDL::JntArray> qs;
  KdlFixture() {
    const ViperModel m = test::viper850();
    std::mt19937_64 rng(2024);
    for (std::size_t n = 0; n < kSamples; ++n) {
      KDL::JntArray q(6);
      for (int i = 0; i < 6; ++i) {
        q(static_cast<unsigned>(i)) =
            std::uniform_real_distribution<double>(m.limits().lower[i], m.limits().upper[i])(rng);
      }
      qs.push_back(q);
    }
  }
};

const KdlFixture& fixture() {
  static const KdlFixture f;
  return f;
}

void BM_KdlViperFk(benchmark::State& state) {
  KDL::ChainFkSolverPos_recursive fk(fixture().chain);
  KDL::Frame T;
  std::size_t i = 0;
  for (auto _ : state) {
    fk.JntToCart(fixture().qs[i++ & (kSamples - 1)], T);
    benchmark::DoNotOptimize(T);
  }
}
BENCHMARK(BM_KdlViperFk);

void BM_KdlViperJacobian(benchmark::State& state) {
  KDL::ChainJntToJacSolver jac(fixture().chain);
  KDL::Jacobian J(6);
  std::size_t i = 0;
  for (auto _ : state) {
    jac.JntToJac(fixture().qs[i++ & (kSamples - 1)], J);
    benchmark::DoNotOptimize(J.data);
  }
}
BENCHMARK(BM_KdlViperJacobian);

void BM_KdlViperIkNumeric(benchmark::State& state) {
  const ViperModel m = test::viper850();
  const KDL::Chain& chain = fixture().chain;
  KDL::JntArray qmin(6), qmax(6);
  for (unsigned i = 0; i < 6; ++i) {
    qmin(i) = m.limits().lower[static_cast<int>(i)];
    qmax(i) = m.limits().upper[static_cast<int>(i)];
  }
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainIkSolverVel_pinv vel(chain);
  KDL::ChainIkSolverPos_NR_JL ik(chain, qmin, qmax, fk, vel, 100, 1e-9);
  std::vector<KDL::Frame> targets(kSamples);
  std::vector<KDL::JntArray> seeds;
  for (std::size_t n = 0; n < kSamples; ++n) {
    fk.JntToCart(fixture().qs[n], targets[n]);
    KDL::JntArray seed = fixture().qs[n];
    for (unsigned i = 0; i < 6; ++i) seed(i) += 0.05;
    seeds.push_back(seed);
  }
  KDL::JntArray out(6);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & (kSamples - 1);
    int rc = ik.CartToJnt(seeds[k], targets[k], out);
    benchmark::DoNotOptimize(rc);
  }
}
BENCHMARK(BM_KdlViperIkNumeric);

}  // namespace
}  // namespace isc
