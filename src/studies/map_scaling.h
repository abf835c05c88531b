#pragma once
// How the work grows with the map: site check (load, volumes, buffers),
// render and plan times on the paper sample's own map, on a map with one
// 100,000-vertex outline and on a map of 22,500 small volumes, all in one run,
// so that the ratios to the small map hold on any machine.

#include <string>
#include <vector>

namespace dzbrief {

struct MapScalingRow {
  std::string map;          ///< "paper sample", "100k-vertex outline", "22,500 volumes"
  size_t features = 0, vertices = 0;
  double check_s = 0, render_s = 0, plan_s = 0;  ///< wall-clock seconds
  bool verified = false;    ///< the plan (seed 1, `iterations`) verified
};

/// Writes the two large maps into `scratch_dir` (which must exist), then times
/// each map. The sample site file is `sample_site`; plans use one search of
/// `iterations` SST iterations.
std::vector<MapScalingRow> runMapScaling(const std::string& sample_site, const std::string& scratch_dir,
                                         unsigned iterations = 2000);

}  // namespace dzbrief
