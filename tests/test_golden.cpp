// Golden plans: each row of tests/golden/plans.txt is planned deterministically
// (one search, seed + iterations) and must give the same cost, touchdown and
// bank schedule within the row's tolerances. A change that moves a plan must
// update the table on purpose: run this test with DZBRIEF_UPDATE_GOLDEN=1,
// review the diff of tests/golden/plans.txt and commit it.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/units.h"
#include "planner/landing_planner.h"
#include "test_util.h"

using namespace dzbrief;
using dzbrief::testing::sourcePath;

namespace {

struct GoldenRow {
  std::string site, method;
  unsigned seed = 1, iterations = 0;
  double wind_from_deg = -1, wind_kt = 0;  // -1: the site's wind
  double cost = 0, cost_tol = 0, td_north = 0, td_east = 0, td_tol_m = 0;
  std::string bank_hash;
};

// FNV-1a over the bank of every sample, rounded to 1e-4 degree.
std::string bankHash(const VerifiedPlan& plan) {
  uint64_t h = 1469598103934665603ull;
  for (const auto& s : plan.samples) {
    const long long v = std::llround(radToDeg(s.bank) * 1e4);
    for (int k = 0; k < 8; ++k) {
      h ^= static_cast<uint64_t>(v >> (8 * k)) & 0xff;
      h *= 1099511628211ull;
    }
  }
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

const std::string kTable = sourcePath("tests/golden/plans.txt");

}  // namespace

TEST(Golden, PlansMatchTheirRecordedValues) {
  std::ifstream in(kTable);
  ASSERT_TRUE(in) << kTable;
  std::vector<std::string> header;
  std::vector<GoldenRow> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') {
      header.push_back(line);
      continue;
    }
    std::istringstream cells(line);
    GoldenRow r;
    cells >> r.site >> r.method >> r.seed >> r.iterations >> r.wind_from_deg >> r.wind_kt >> r.cost >> r.cost_tol >>
        r.td_north >> r.td_east >> r.td_tol_m >> r.bank_hash;
    ASSERT_FALSE(cells.fail()) << "bad row: " << line;
    rows.push_back(r);
  }
  ASSERT_GE(rows.size(), 4u);
  const bool update = std::getenv("DZBRIEF_UPDATE_GOLDEN") != nullptr;
  for (GoldenRow& r : rows) {
    auto site = loadSiteOrThrow(sourcePath(r.site));
    PlanRequest in = PlanRequest::forSite(*site);
    in.settings.method = *methodNamed(r.method);
    in.settings.seed = r.seed;
    in.settings.iterations = r.iterations;
    in.settings.threads = 1;
    if (r.wind_from_deg >= 0) in.setWind(WindProfile(WindVector::fromDirection(degToRad(r.wind_from_deg), knotsToMs(r.wind_kt))));
    PlanOutcome o = planLanding(in);
    ASSERT_TRUE(o.verified()) << r.site << " " << r.method << ": " << o.reason;
    const FlightState& td = o.plan.samples.back().state;
    if (update) {
      r.cost = o.plan.cost;
      r.td_north = td.north;
      r.td_east = td.east;
      r.bank_hash = bankHash(o.plan);
      continue;
    }
    const std::string what = r.site + " " + r.method + " seed " + std::to_string(r.seed);
    EXPECT_NEAR(o.plan.cost, r.cost, r.cost_tol) << what;
    EXPECT_NEAR(td.north, r.td_north, r.td_tol_m) << what;
    EXPECT_NEAR(td.east, r.td_east, r.td_tol_m) << what;
    EXPECT_EQ(bankHash(o.plan), r.bank_hash) << what << ": the bank schedule changed";
  }
  if (update) {
    std::ofstream out(kTable);
    for (const auto& h : header) out << h << "\n";
    for (const auto& r : rows) {
      char buf[512];
      std::snprintf(buf, sizeof buf, "%-26s %-10s %4u %10u %8.1f %6.1f %10.6f %8.6f %10.3f %10.3f %6.3f %s\n",
                    r.site.c_str(), r.method.c_str(), r.seed, r.iterations, r.wind_from_deg, r.wind_kt, r.cost,
                    r.cost_tol, r.td_north, r.td_east, r.td_tol_m, r.bank_hash.c_str());
      out << buf;
    }
  }
}
