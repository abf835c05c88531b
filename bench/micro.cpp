// Micro-benchmarks for the planner's hot loop: propagation, collision checks
// and nearest neighbours. Each has a baseline in the same binary, so compare
// ratios from one run, not absolute times across machines.

#include <benchmark/benchmark.h>
#include <ompl/datastructures/NearestNeighborsGNAT.h>

#include <array>
#include <memory>
#include <random>

#include "canopy/flight.h"
#include "core/units.h"
#include "planner/grid_nearest_neighbors.h"
#include "planner/verifier.h"
#include "site/constraints.h"

using namespace dzbrief;

namespace {

const Site& elsinore() {
  static std::unique_ptr<Site> site = loadSiteOrThrow(std::string(DZBRIEF_SOURCE_DIR) + "/sites/elsinore.json");
  return *site;
}

CanopyParams canopy() {
  CanopyParams p;
  p.airspeed_ms = 15;
  p.glide_ratio = 3;
  return p;
}

// Propagation: one second of constant bank, closed form...
void BM_PropagateClosedForm1s(benchmark::State& state) {
  CanopyModel model(canopy());
  WindProfile wind(WindVector{-3, -3});
  FlightState s{0, 0, 1000, 0, 0};
  for (auto _ : state) {
    s = model.flyConstantBank(s, 0.3, 1.0, wind);
    if (s.h < 200) s.h = 1000;
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_PropagateClosedForm1s);

// ...against the baseline: RK4 at 0.1 s (ten steps) for the same second.
void BM_PropagateRk4Baseline1s(benchmark::State& state) {
  CanopyModel model(canopy());
  WindProfile wind(WindVector{-3, -3});
  FlightSimulator sim(model, wind, FinalApproachRules{});
  FlightState s{0, 0, 1000, 0, 0};
  BankSchedule ramp{{0.3, 0.3 + 1e-9, 1.0}};  // a (tiny) ramp forces RK4
  for (auto _ : state) {
    sim.fly(s, ramp, 0.1, false, [&](const FlightSample&, const FlightSample& b) {
      s = b.state;
      return true;
    });
    if (s.h < 200) s.h = 1000;
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_PropagateRk4Baseline1s);

// Collision checks: random 25 m swept segments against all Elsinore volumes.
void BM_SweptSegmentAllVolumes(benchmark::State& state) {
  ConstraintSet c(elsinore());
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> pos(-1500, 1500), h(0, 1000), step(-25, 25);
  std::vector<std::pair<Point3, Point3>> segs;
  for (int i = 0; i < 4096; ++i) {
    Point3 a{pos(rng), pos(rng), h(rng)};
    segs.push_back({a, {a.north + step(rng), a.east + step(rng), a.h - 3}});
  }
  size_t i = 0;
  for (auto _ : state) {
    const auto& s = segs[i++ & 4095];
    benchmark::DoNotOptimize(c.volumeHit(s.first, s.second));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SweptSegmentAllVolumes);

void BM_PointAllVolumes(benchmark::State& state) {
  ConstraintSet c(elsinore());
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> pos(-1500, 1500), h(0, 1000);
  std::vector<Point3> pts;
  for (int i = 0; i < 4096; ++i) pts.push_back({pos(rng), pos(rng), h(rng)});
  size_t i = 0;
  for (auto _ : state) {
    const auto& p = pts[i++ & 4095];
    benchmark::DoNotOptimize(c.volumeHit(p, p));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PointAllVolumes);

// Nearest neighbours on (north, east, h): the planner's grid against OMPL's GNAT.
using Point = std::array<double, 3>;
double dist(const Point* a, const Point* b) {
  return std::sqrt((a->at(0) - b->at(0)) * (a->at(0) - b->at(0)) + (a->at(1) - b->at(1)) * (a->at(1) - b->at(1)) +
                   (a->at(2) - b->at(2)) * (a->at(2) - b->at(2)));
}

template <typename NN>
void nearestBench(benchmark::State& state, NN& nn) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> xy(-1500, 1500), h(0, 1000);
  static std::vector<Point> pts(20000), queries(1024);
  for (auto& p : pts) p = {xy(rng), xy(rng), h(rng)};
  for (auto& q : queries) q = {xy(rng), xy(rng), h(rng)};
  nn.setDistanceFunction([](const Point* const& a, const Point* const& b) { return dist(a, b); });
  for (auto& p : pts) nn.add(&p);
  std::vector<const Point*> out;
  size_t i = 0;
  for (auto _ : state) {
    nn.nearestR(&queries[i++ & 1023], 60.0, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_NearestR60_Grid_20k(benchmark::State& state) {
  GridNearestNeighbors<const Point*> nn([](const Point* const& p) { return *p; }, 60.0);
  nearestBench(state, nn);
}
BENCHMARK(BM_NearestR60_Grid_20k);

void BM_NearestR60_OmplGnatBaseline_20k(benchmark::State& state) {
  ompl::NearestNeighborsGNAT<const Point*> nn;
  nearestBench(state, nn);
}
BENCHMARK(BM_NearestR60_OmplGnatBaseline_20k);

// The dense verification of a whole Elsinore-length flight (about 200 s).
void BM_VerifyWholeFlight(benchmark::State& state) {
  const Site& site = elsinore();
  CanopyModel model(canopy());
  WindProfile wind(WindVector::fromDirection(degToRad(300), 4));
  FlightSimulator sim(model, wind, site.final_approach);
  ConstraintSet c(site);
  FlightCheck check(c, sim);
  FlightState start{1000, 1000, 1000, degToRad(200), 0};
  BankSchedule schedule{{0.1, -0.1, 60}, {-0.1, 0.05, 60}, {0.05, 0.0, 600}};
  for (auto _ : state) benchmark::DoNotOptimize(verifyPlan(sim, check, start, schedule));
}
BENCHMARK(BM_VerifyWholeFlight)->Unit(benchmark::kMillisecond);

}  // namespace
