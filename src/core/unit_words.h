#pragma once
// Heights and speeds as the sheets and messages write them: the pilot's
// unit first (feet, knots), with the metric value beside it.

#include <string>

namespace dzbrief {

/// "3300 ft (1006 m)".
std::string heightWords(double h_m);

/// "10 kt (5.1 m/s)".
std::string speedWords(double speed_ms);

}  // namespace dzbrief
