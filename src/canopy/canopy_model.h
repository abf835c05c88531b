#pragma once
// The paper's point-mass parafoil kinematics (Fainkich et al., eq. 2-3), in a
// north/east/up frame with compass headings and right-positive bank:
//   dn/dt = V cos(gamma) cos(psi) + w_n      dh/dt = V sin(gamma)
//   de/dt = V cos(gamma) sin(psi) + w_e      dpsi/dt = (g / V) tan(phi)
//   gamma = atan(-1 / (cos(phi) L/D))        dJ/dt = phi^2

#include <string>

#include "canopy/wind.h"

namespace dzbrief {

/// A canopy's two constant characteristics plus the pilot's bank limit.
struct CanopyParams {
  std::string name = "generic";
  double airspeed_ms = 15.0;
  double glide_ratio = 3.0;
  double max_bank_rad = 0.5235987755982988;  // 30 deg
};

/// Why a canopy's figures cannot be flown, or "" when they can. The one set
/// of bounds that site files, flags and the model itself use; the text
/// describes the value, and the caller names where it came from.
std::string airspeedProblem(double airspeed_ms);
std::string glideRatioProblem(double glide_ratio);
std::string bankLimitProblem(double max_bank_rad);

/// Position in the site frame (metres from the origin, height above the
/// landing area), compass heading (radians) and the running cost of bank.
struct FlightState {
  double north = 0.0;
  double east = 0.0;
  double h = 0.0;
  double heading = 0.0;
  double cost = 0.0;  ///< integral of bank^2 dt, rad^2 s
};

/// Time derivatives of a FlightState.
struct FlightRates {
  double north, east, h, heading, cost;
};

/// The speeds that depend on bank alone, found together (see CanopyModel::atBank).
struct BankTerms {
  double horizontal_ms;  ///< V cos(gamma)
  double sink_ms;        ///< -V sin(gamma), positive down
  double turn_rate;      ///< (g / V) tan(phi), rad/s
};

class CanopyModel {
 public:
  /// Throws std::invalid_argument for figures the *Problem functions refuse.
  explicit CanopyModel(CanopyParams params);

  const CanopyParams& params() const { return params_; }
  double maxBank() const { return params_.max_bank_rad; }

  /// Flight-path angle gamma (negative: descending).
  double glideAngle(double bank) const;
  /// Sink rate, positive down, m/s.
  double sinkRate(double bank) const;
  /// Horizontal airspeed V cos(gamma), m/s.
  double horizontalAirspeed(double bank) const;
  /// Heading rate, rad/s, positive for a right turn.
  double turnRate(double bank) const;
  /// The bank whose heading rate is `rate` (the inverse of turnRate), which
  /// may exceed maxBank().
  double bankForTurnRate(double rate) const;
  /// All three at once, with one cosine, one sine and a square root: the
  /// flight model's inner loop calls this four times per RK4 step.
  BankTerms atBank(double bank) const;
  /// Air-relative turn radius, metres (infinite for wings level).
  double turnRadius(double bank) const;

  /// The state's rates of change at `bank`, whose terms (atBank(bank)) the
  /// caller has found: RK4 asks for each bank's twice (BankTermsMemo).
  FlightRates rates(const FlightState& s, double bank, const BankTerms& terms, const WindProfile& wind) const;

  /// Exact closed-form flight at constant bank for dt seconds: a circular arc
  /// in the air mass plus the wind drift (exact for piecewise-linear profiles).
  FlightState flyConstantBank(const FlightState& s, double bank, double dt,
                              const WindProfile& wind) const;

 private:
  CanopyParams params_;
};

}  // namespace dzbrief
