#pragma once
// One planning problem, built in one place and validated once: the site model
// (geometry, frame and rules), the conditions of the flight (canopy, wind,
// opening) and the planner's configuration. Every command and study plans
// from a PlanRequest; none recomputes the opening by hand.

#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "canopy/canopy_model.h"
#include "canopy/flight.h"
#include "canopy/wind.h"
#include "core/diagnostics.h"
#include "site/site.h"
#include "site/traffic.h"

namespace dzbrief {

/// How the search flies below the hand-over, and whether its plan is polished.
enum class Method {
  kSstSmooth,  ///< sst-gate, then its plan polished into a smooth, cheaper one (default)
  kSstGate,    ///< SST whose propagator flies the law from the hand-over crossing to touchdown
  kSst,        ///< the paper's method: plain SST, law flown step by step below the hand-over
};
constexpr Method kAllMethods[] = {Method::kSstSmooth, Method::kSstGate, Method::kSst};
/// "sst-smooth", "sst-gate" or "sst".
const char* methodName(Method method);
/// The method called `name`; nullopt for any other text.
std::optional<Method> methodNamed(const std::string& name);
/// The names, for messages: "sst-smooth, sst-gate or sst".
std::string methodNames();

/// A box of winds around the forecast that a plan must stay safe in, flown
/// by the pilot model (robust/robust_planner.h): every surface speed within
/// speed_kt of the forecast's and every direction within direction_deg,
/// the profile turned and offset as a whole. Empty: plan for the forecast alone.
struct RobustSpec {
  double speed_kt = 0.0;
  double direction_deg = 0.0;
  /// "forecast": the box is the forecast's own spread (see
  /// forecastSpread in robust/robust_planner.h), found for each condition;
  /// `resolved` once the speed and direction are that spread.
  bool from_forecast = false;
  bool resolved = false;
  bool pending() const { return from_forecast && !resolved; }
  bool empty() const { return !pending() && speed_kt <= 0.0 && direction_deg <= 0.0; }
  /// "4kt,20deg"; "forecast" while pending; "" when empty.
  std::string text() const;
  /// "±4 kt (2.1 m/s) and ±20°", with "(the forecast's spread)" when it is.
  std::string words() const;
};
/// The largest box parseRobustSpec accepts (and forecastSpread makes).
constexpr double kMaxRobustSpeedKt = 20.0;
constexpr double kMaxRobustDirectionDeg = 90.0;
/// Parses "4kt,20deg" (either order; either part alone; "forecast" for the
/// forecast's own spread; "none" or "0" for empty, while a box of no width
/// such as "0kt,0deg" is refused). Throws InputError that says what is wrong
/// and shows the form.
RobustSpec parseRobustSpec(const std::string& text);

/// The planner's configuration. A site file's "planner" section sets the
/// defaults, and the command line overrides them.
struct PlannerSettings {
  Method method = Method::kSstSmooth;
  double time_s = 5.0;
  unsigned iterations = 0;  ///< 0: no iteration limit
  unsigned seed = 1;
  double step_s = 1.0;
  unsigned min_steps = 1;
  unsigned max_steps = 10;
  double selection_radius_m = 60.0;
  double pruning_radius_m = 20.0;
  double goal_bias = 0.2;
  bool prune = true;  ///< sst-gate and sst-smooth: free dominated SST nodes
  /// sst-gate and sst-smooth: at most this many SST witnesses (0: no limit).
  /// Once reached, new samples compete with the nearest witness's node, so
  /// the tree and the memory stop growing.
  unsigned max_witnesses = 20000;
  /// sst-smooth: flights the smoother tries in each of its rounds.
  unsigned polish_evaluations = 800;
  /// sst-smooth: SST iterations between two of the smoother's rounds.
  unsigned sst_round_iterations = 2000;
  /// Independent searches run in parallel, search i with seed + i * kSeedStride;
  /// the cheapest verified plan wins.
  unsigned threads = 1;
  /// Plan for a box of winds, not only the forecast (empty: the forecast alone).
  RobustSpec robust;
  /// Flights the robust search may try per plan (see robust/robust_planner.h).
  unsigned robust_evaluations = 3000;
};

/// Reads a site file's "planner" section (null: none) over the defaults.
/// Every problem goes to diags, named "planner.KEY".
PlannerSettings readPlannerSettings(const nlohmann::json& section, DiagnosticList& diags);

struct PlanRequest {
  const Site* site = nullptr;  ///< not owned; outlives the request and every plan of it
  CanopyParams canopy;
  WindProfile wind;
  SurfaceWindSpread surface_spread;  ///< gusts and a variable direction: checked, not flown
  FlightState start;                 ///< see setWind and setOpening
  PlannerSettings settings;
  /// The landing areas the plan may end in (positions in site->map.features);
  /// empty: every one. The studies set it to try the main area first.
  std::vector<int> landing_areas;
  /// Other canopies of a load to keep separated from (null: alone in the
  /// sky), and when this canopy opens on the load's clock (seconds from the
  /// load's first opening; see site/traffic.h).
  std::shared_ptr<const Traffic> traffic;
  double opening_clock_s = 0.0;

  /// The site's defaults: its canopy, its wind, the opening its rule gives
  /// for that wind, and its planner section. Throws InputError naming the
  /// site file if the planner section is wrong.
  static PlanRequest forSite(const Site& site);

  /// The wind of the flight. Unless setOpening fixed the opening, it follows
  /// the site's opening rule for this wind.
  void setWind(const WindProfile& wind, const SurfaceWindSpread& spread = {});
  /// A fixed opening state, kept whatever the wind.
  void setOpening(const FlightState& opening);
  bool openingGiven() const { return opening_given_; }

 private:
  bool opening_given_ = false;
};

}  // namespace dzbrief
