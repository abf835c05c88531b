#pragma once
// The safety rules for one piece of flown trajectory. The planner's propagator
// and the verifier both apply them to every chunk between two samples.

#include <string>

#include "canopy/flight.h"
#include "site/constraints.h"

namespace dzbrief {

class FlightCheck {
 public:
  FlightCheck(const ConstraintSet& constraints, const FlightSimulator& sim)
      : constraints_(constraints), sim_(sim) {}

  /// Empty if the chunk from-to is safe; otherwise what it breaks.
  std::string violation(const FlightSample& from, const FlightSample& to) const;
  /// The same rules without building a message (the search's hot path).
  /// Sample times are seconds since the opening (see ConstraintSet::setTraffic).
  bool ok(const FlightSample& from, const FlightSample& to) const { return firstBroken(from, to) == Rule::kNone; }
  /// Every rule but separation from other canopies, for flights whose time
  /// since the opening is not known (the gate library's finals).
  bool okIgnoringTraffic(const FlightSample& from, const FlightSample& to) const {
    return firstBroken(from, to, nullptr, nullptr, nullptr, false) == Rule::kNone;
  }

  /// How far, in radians, the heading at the hand-over (the sample `to` of
  /// the chunk that reaches it) is beyond the angle the hand-over rule
  /// allows; 0 within it. The smoother grades unsafe flights by it.
  double handoverHeadingExcess(const FlightSample& to) const;

  const ConstraintSet& constraints() const { return constraints_; }

 private:
  enum class Rule {
    kNone, kBank, kLowBank, kWorkspace, kVolume, kSeparation, kLandingSeparation, kHandoverHeading, kFinalBank, kFinalHeading, kOutsideLanding
  };
  /// The first rule the chunk breaks, and the sample it breaks it at.
  Rule firstBroken(const FlightSample& from, const FlightSample& to, const FlightSample** where = nullptr,
                   const SiteFeature** volume = nullptr, const TrafficTrack** other = nullptr,
                   bool with_traffic = true) const;

  const ConstraintSet& constraints_;
  const FlightSimulator& sim_;
};

}  // namespace dzbrief
