#include "canopy/canopy_model.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "core/units.h"

namespace dzbrief {

std::string airspeedProblem(double v) {
  if (std::isfinite(v) && v > 0.0 && v <= 60.0) return "";
  return "the airspeed must be more than 0 and at most 60 m/s (117 kt), not " + fmt::format("{:g}", v) + " m/s";
}

std::string glideRatioProblem(double ld) {
  if (std::isfinite(ld) && ld > 0.0 && ld < 20.0) return "";
  return "the glide ratio must be between 0 and 20, not " + fmt::format("{:g}", ld);
}

std::string bankLimitProblem(double bank) {
  if (std::isfinite(bank) && bank > 0.0 && bank < degToRad(80.0)) return "";
  return "the bank limit must be between 0 and 80 degrees, not " + fmt::format("{:g}", radToDeg(bank));
}

CanopyModel::CanopyModel(CanopyParams params) : params_(std::move(params)) {
  for (const std::string& why : {airspeedProblem(params_.airspeed_ms), glideRatioProblem(params_.glide_ratio),
                                 bankLimitProblem(params_.max_bank_rad)})
    if (!why.empty()) throw std::invalid_argument("canopy \"" + params_.name + "\": " + why);
}

double CanopyModel::glideAngle(double bank) const {
  return std::atan(-1.0 / (std::cos(bank) * params_.glide_ratio));
}

// With k = (L/D) cos(phi), tan(gamma) = -1/k, so cos(gamma) = k / sqrt(1 + k^2)
// and sin(gamma) = -1 / sqrt(1 + k^2): no atan, and no trig of gamma.
BankTerms CanopyModel::atBank(double bank) const {
  const double c = std::cos(bank), k = params_.glide_ratio * c;
  const double r = params_.airspeed_ms / std::sqrt(1.0 + k * k);
  return {k * r, r, kGravity / params_.airspeed_ms * std::sin(bank) / c};
}

double CanopyModel::sinkRate(double bank) const { return atBank(bank).sink_ms; }

double CanopyModel::horizontalAirspeed(double bank) const { return atBank(bank).horizontal_ms; }

double CanopyModel::turnRate(double bank) const { return atBank(bank).turn_rate; }

double CanopyModel::bankForTurnRate(double rate) const { return std::atan(rate * params_.airspeed_ms / kGravity); }

double CanopyModel::turnRadius(double bank) const {
  const BankTerms b = atBank(bank);
  return b.turn_rate == 0.0 ? std::numeric_limits<double>::infinity() : b.horizontal_ms / std::abs(b.turn_rate);
}

FlightRates CanopyModel::rates(const FlightState& s, double bank, const BankTerms& b, const WindProfile& wind) const {
  const WindVector w = wind.at(s.h);
  return {b.horizontal_ms * std::cos(s.heading) + w.north, b.horizontal_ms * std::sin(s.heading) + w.east,
          -b.sink_ms, b.turn_rate, bank * bank};
}

FlightState CanopyModel::flyConstantBank(const FlightState& s, double bank, double dt,
                                         const WindProfile& wind) const {
  const BankTerms b = atBank(bank);
  const double vh = b.horizontal_ms, omega = b.turn_rate;
  FlightState out = s;
  double turn = omega * dt;
  if (std::abs(turn) < 1e-9) {
    // Straight flight, with the second-order term of the arc kept.
    out.north += vh * dt * (std::cos(s.heading) - 0.5 * turn * std::sin(s.heading));
    out.east += vh * dt * (std::sin(s.heading) + 0.5 * turn * std::cos(s.heading));
  } else {
    double r = vh / omega;
    out.north += r * (std::sin(s.heading + turn) - std::sin(s.heading));
    out.east += r * (std::cos(s.heading) - std::cos(s.heading + turn));
  }
  out.h = s.h - b.sink_ms * dt;
  out.heading = wrapPi(s.heading + turn);
  out.cost = s.cost + bank * bank * dt;
  WindVector drift = wind.driftOverLinearDescent(s.h, out.h, dt);
  out.north += drift.north;
  out.east += drift.east;
  return out;
}

}  // namespace dzbrief
