// `conisim bench simd [--repeats N]`: each kernel that has vector-instruction variants
// (conisim/core/simd.hpp), timed at every level this CPU runs, the levels interleaved round by
// round in one process (so a slow spell of a shared machine hits all of them alike), and their
// outputs compared bit for bit: exit 1 if any variant's differ from the baseline's.
#include <chrono>
#include <cstring>
#include <ostream>
#include <sstream>
#include <vector>

#include "bench.hpp"
#include "conisim/core/simd.hpp"
#include "conisim/math/bunch_kaufman.hpp"
#include "conisim/math/rng.hpp"
#include "conisim/math/stats.hpp"
#include "conisim/planning/coni_oa.hpp"
#include "conisim/planning/velocity_obstacles.hpp"

namespace conisim::cli {
namespace {

/// VO's inner loop as Table I's VO cells run it: 100 neighbours, the 250 candidates of one step.
struct VoWork {
  static constexpr int kNeighbours = 100, kCandidates = 250;
  std::vector<float> rx, ry, rz, vx, vy, vz, cand;
  VoWork() {
    Rng rng(2026, "bench/simd/vo");
    for (int j = 0; j < kNeighbours; ++j) {
      rx.push_back(static_cast<float>(rng.uniform(-6.0, 6.0))),
          ry.push_back(static_cast<float>(rng.uniform(-6.0, 6.0)));
      rz.push_back(static_cast<float>(rng.uniform(-1.0, 1.0)));
      vx.push_back(static_cast<float>(rng.uniform(-1.0, 1.0))),
          vy.push_back(static_cast<float>(rng.uniform(-1.0, 1.0)));
      vz.push_back(0.0f);
    }
    for (int k = 0; k < 3 * kCandidates; ++k) cand.push_back(static_cast<float>(rng.uniform(-2.0, 2.0)));
  }
  /// One step's candidates; the results go to out (kCandidates floats).
  void run(SimdLevel level, float* out) const {
    const TimeToCollisionKernel f = time_to_collision_kernel(level);
    for (int k = 0; k < kCandidates; ++k)
      out[k] = f(rx.data(), ry.data(), rz.data(), vx.data(), vy.data(), vz.data(), kNeighbours, cand[3 * k],
                 cand[3 * k + 1], cand[3 * k + 2], 0.36f, 1.0f);
  }
  std::size_t out_size() const { return kCandidates; }
};

/// The dense solver's work in one NMPC iteration: a KKT matrix [H J^T; J -delta I] of the
/// condensed problem's size (80 inputs, 20 v_z rows), factored and solved.
struct KktWork {
  static constexpr int kN = 100, kInputs = 80;
  std::vector<double> kkt, rhs;
  mutable std::vector<double> a;
  mutable std::vector<int> piv;
  KktWork() : kkt(kN * kN, 0.0), rhs(kN), a(kN * kN), piv(kN) {
    Rng rng(2026, "bench/simd/kkt");
    std::vector<double> m(kInputs * kInputs);
    for (double& x : m) x = rng.normal();
    for (int j = 0; j < kInputs; ++j)
      for (int i = j; i < kInputs; ++i) {
        double s = i == j ? 1.0 : 0.0;
        for (int t = 0; t < kInputs; ++t) s += m[i + t * kInputs] * m[j + t * kInputs];
        kkt[i + j * kN] = s;
      }
    for (int i = kInputs; i < kN; ++i) {
      for (int j = 0; j < kInputs; ++j) kkt[i + j * kN] = rng.normal();
      kkt[i + i * kN] = -1e-8;
    }
    for (double& x : rhs) x = rng.normal();
  }
  /// Factor and solve; the factors and the solution go to out (kN * kN + kN doubles).
  void run(SimdLevel level, double* out) const {
    a = kkt;
    bunch_kaufman_factor_kernel(level)(a.data(), kN, kN, piv.data(), BunchKaufmanOptions{});
    std::memcpy(out, a.data(), sizeof(double) * a.size());
    std::memcpy(out + a.size(), rhs.data(), sizeof(double) * kN);
    bunch_kaufman_solve_kernel(level)(a.data(), kN, kN, piv.data(), out + a.size());
  }
  std::size_t out_size() const { return kN * kN + kN; }
};

/// CoNi-OA's Eq. 5-7 kernel as `bench planner` runs it: 4,000 points ahead of the UAV, r(xi) at 20
/// positions outside the cloud (one plan's steps; no point in the near band, so this times the
/// vectorised pass alone), with the weighted centroid (coni_oa_dynamic) at every other one.
struct ConiOaWork {
  static constexpr int kPoints = 4000, kQueries = 20;
  std::vector<Eigen::Vector3f> points;
  std::vector<Eigen::Vector3d> queries;
  mutable PointsSoA soa;
  ConiOaWork() {
    Rng rng(2026, "bench/simd/coni_oa");
    for (int i = 0; i < kPoints; ++i) {  // one draw per statement: a call's argument order is unspecified
      const double x = rng.uniform(1.0, 8.0), y = rng.uniform(-4.0, 4.0), z = rng.uniform(0.0, 3.0);
      points.emplace_back(Eigen::Vector3d(x, y, z).cast<float>());
    }
    for (int k = 0; k < kQueries; ++k) queries.emplace_back(-2.0 + 0.1 * k, rng.uniform(-0.5, 0.5), 1.0);
  }
  /// The points' conversion, then every query; r, the raw weight sum (and centroid) go to out.
  void run(SimdLevel level, double* out) const {
    soa.simd = level;
    soa.assign(points, Eigen::Vector3d(0.0, 0.0, 1.0));
    const ConiOaParams p;
    for (int k = 0; k < kQueries; ++k) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      const Eigen::Vector3d r =
          reference_direction_simd(p, queries[static_cast<std::size_t>(k)], soa, out + 7 * k + 3, k % 2 ? &c : nullptr);
      for (int d = 0; d < 3; ++d) out[7 * k + d] = r[d], out[7 * k + 4 + d] = c[d];
    }
  }
  std::size_t out_size() const { return 7 * kQueries; }
};

template <class Work, class T> BenchRecord measure(const char* kernel, const char* what, const Work& work, int rounds,
                                                   int calls_per_round, bool* identical) {
  std::vector<SimdLevel> levels;
  for (int l = 0; l <= static_cast<int>(cpu_simd_level()); ++l) levels.push_back(static_cast<SimdLevel>(l));
  std::vector<std::vector<double>> ns(levels.size());
  std::vector<std::vector<T>> out(levels.size(), std::vector<T>(work.out_size()));
  for (int r = 0; r < rounds; ++r)
    for (std::size_t l = 0; l < levels.size(); ++l) {
      const auto t0 = std::chrono::steady_clock::now();
      for (int c = 0; c < calls_per_round; ++c) work.run(levels[l], out[l].data());
      ns[l].push_back(std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() /
                      calls_per_round);
    }
  BenchRecord rec;
  rec.add("benchmark", std::string("simd")).add("kernel", std::string(kernel)).add("work", std::string(what));
  rec.add("rounds", static_cast<std::int64_t>(rounds));
  std::ostringstream text;
  text << kernel << " (" << what << "), median of " << rounds << " interleaved rounds:";
  const double base = percentile(ns[0], 0.5);
  bool same = true;
  for (std::size_t l = 0; l < levels.size(); ++l) {
    const double med = percentile(ns[l], 0.5);
    const bool eq = std::memcmp(out[l].data(), out[0].data(), sizeof(T) * out[l].size()) == 0;
    same = same && eq;
    const std::string name(to_string(levels[l]));
    rec.add(BenchFigure{name + "_ns", med, "ns"});
    if (l > 0) rec.add(BenchFigure{name + "_speedup", base / med, "x"}).add(name + "_identical", eq);
    text << " " << name << " " << med << " ns" << (l > 0 ? (eq ? " (identical)" : " (DIFFERS)") : "");
  }
  text << "; in use: " << to_string(simd_level()) << "\n";
  rec.add("in_use", std::string(to_string(simd_level())));
  rec.text = text.str();
  *identical = *identical && same;
  return rec;
}

}  // namespace

BenchResult bench_simd(const BenchOptions& o, std::ostream& log) {
  log << "bench simd: CPU level " << to_string(cpu_simd_level()) << ", in use " << to_string(simd_level()) << "\n";
  const int rounds = std::max(1, o.repeats) * 20;
  bool identical = true;
  BenchResult result;
  result.records.push_back(measure<VoWork, float>("vo_time_to_collision", "250 candidates x 100 neighbours", VoWork{},
                                                  rounds, 40, &identical));
  result.records.push_back(measure<KktWork, double>("bunch_kaufman", "100 x 100 KKT matrix, factor + solve", KktWork{},
                                                    rounds, 40, &identical));
  result.records.push_back(measure<ConiOaWork, double>("coni_oa_field", "4,000 points, r(xi) at 20 positions",
                                                       ConiOaWork{}, rounds, 10, &identical));
  result.outcome = identical ? BenchOutcome::measured : BenchOutcome::results_differ;
  return result;
}

}  // namespace conisim::cli
