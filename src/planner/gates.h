#pragma once
// Final-approach gates: states at the hand-over height from which the
// final-approach law flies a safe final into a landing area. Found by flying
// the law once per heading and checking that final, moved to each candidate,
// chunk by chunk with the verifier's rules. Gates only guide the search.

#include <string>
#include <vector>

#include "planner/flight_check.h"

namespace dzbrief {

struct Gate {
  double north = 0.0, east = 0.0;  ///< at the hand-over height
  double heading = 0.0;
  double final_cost = 0.0;  ///< the law's final from here to touchdown, rad^2 s
};

/// Gates whose law-flown finals touch down on a grid of points `spacing_m`
/// apart inside the landing areas, for hand-over headings within +-90 deg of
/// the final heading in steps of `heading_step_deg`; when those give none,
/// for the headings beyond, at most 5 deg and 10 m apart (finals that begin
/// with a turn of more than 90 deg, which a site's obstacles can leave the
/// only ones). In a wind that depends
/// only on height, the final's displacement depends only on the heading, so
/// one flight per heading places every candidate.
/// The spacing widens on large areas so that each has at most about
/// `max_points` touchdown points. In a load, gates whose finals come down on
/// or pass low over another canopy's touchdown spot are left out, unless
/// that would leave none.
/// When none is found and `why_none` is given, it is set to a sentence for
/// the pilot: the final's ground track in this wind and the rule that its
/// finals break most often.
std::vector<Gate> findGates(const FlightSimulator& sim, const FlightCheck& check, double spacing_m = 20.0,
                            double heading_step_deg = 15.0, size_t max_points = 150, std::string* why_none = nullptr);

/// Whether findGates with these arguments would find a gate; stops at the
/// first it meets, so a wind with a final costs a fraction of findGates.
bool hasAFinal(const FlightSimulator& sim, const FlightCheck& check, double spacing_m, double heading_step_deg,
               size_t max_points, std::string* why_none = nullptr);

}  // namespace dzbrief
