#pragma once
// The files of `dzbrief load`: DIR/summary.json, DIR/load.png (the load
// sheet) and, per jumper, DIR/NN-NAME/ with plan.csv (t_s on the load's
// clock), plan.kml, plan.gpx and sheet.png (the jumper's own sheet, the
// others drawn faintly).

#include <string>
#include <utility>
#include <vector>

#include "studies/load_planning.h"
#include "weather/wind_sources.h"

namespace dzbrief {

/// "03-Ann-Lee": the exit number and the name, with what a folder name
/// cannot hold (a slash, control characters, a leading dot) and spaces made
/// '-', cut to at most 48 bytes on a whole UTF-8 character.
std::string jumperFolderName(size_t exit_index, const std::string& name);

/// Every file of a planned load, by name relative to the output folder.
/// `date` is printed on the sheets when the wind has no valid time.
std::vector<std::pair<std::string, std::string>> loadFiles(const LoadPlan& load, const LoadSpec& spec,
                                                           const WindCondition& wind, const std::string& date);

}  // namespace dzbrief
