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

double CanopyModel::sinkRate(double bank) const {
  return -params_.airspeed_ms * std::sin(glideAngle(bank));
}

double CanopyModel::horizontalAirspeed(double bank) const {
  return params_.airspeed_ms * std::cos(glideAngle(bank));
}

double CanopyModel::turnRate(double bank) const {
  return kGravity / params_.airspeed_ms * std::tan(bank);
}

double CanopyModel::turnRadius(double bank) const {
  double w = std::abs(turnRate(bank));
  return w == 0.0 ? std::numeric_limits<double>::infinity() : horizontalAirspeed(bank) / w;
}

FlightRates CanopyModel::rates(const FlightState& s, double bank, const WindProfile& wind) const {
  double vh = horizontalAirspeed(bank);
  WindVector w = wind.at(s.h);
  return {vh * std::cos(s.heading) + w.north, vh * std::sin(s.heading) + w.east, -sinkRate(bank),
          turnRate(bank), bank * bank};
}

FlightState CanopyModel::flyConstantBank(const FlightState& s, double bank, double dt,
                                         const WindProfile& wind) const {
  double vh = horizontalAirspeed(bank);
  double omega = turnRate(bank);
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
  out.h = s.h - sinkRate(bank) * dt;
  out.heading = wrapPi(s.heading + turn);
  out.cost = s.cost + bank * bank * dt;
  WindVector drift = wind.driftOverLinearDescent(s.h, out.h, dt);
  out.north += drift.north;
  out.east += drift.east;
  return out;
}

}  // namespace dzbrief
