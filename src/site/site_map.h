#pragma once
// A site map: a GeoJSON FeatureCollection, a KML/KMZ file or a GeoPackage in
// WGS84 lon/lat, read with GDAL and projected into the site's local frame. The properties are the site format
// (see sites/README.md).

#include <string>
#include <vector>

#include "core/diagnostics.h"
#include "site/geo_frame.h"
#include "site/volumes.h"

namespace dzbrief {

enum class FeatureKind { kLandingArea, kNoFly };

struct SiteFeature {
  int index = 0;  ///< position in the FeatureCollection, from 0
  std::string name;
  FeatureKind kind = FeatureKind::kNoFly;
  AltitudeBand band;    ///< the whole height range for a landing area
  std::string reason;   ///< text for the briefing
  std::string source;   ///< where the shape comes from (surveyed / estimated)
  double buffer_m = 0.0;  ///< lateral safety margin added around a no-fly area
  /// How far the projected outline's chords may still stray from the map's
  /// edges, which are straight in longitude/latitude (RFC 7946), after
  /// densification (at most kEdgeToleranceM). A no-fly area is grown by it and
  /// a landing area's touchdown margin includes it, so both err on the safe side.
  double edge_deviation_m = 0.0;
  /// A LineString or Point widened by its buffer: `drawn` is then the
  /// corridor, and `area` adds only the edge deviation.
  bool buffered = false;
  /// Landing areas in the order the planner tries them: 1 the main area,
  /// then alternates; off-field areas come after every other.
  int priority = 1;
  bool off_field = false;
  Area drawn;           ///< the polygon as mapped (a line's or point's corridor)
  Area area;            ///< the polygon used for planning (drawn + buffer)
};

/// The landing areas' indices in `features`, grouped in the order a plan
/// tries them: by priority, off-field areas last.
std::vector<std::vector<int>> landingAreaGroups(const std::vector<SiteFeature>& features);

/// Map edges are split in longitude/latitude until each projected piece is within this of the true edge.
constexpr double kEdgeToleranceM = 0.01;

struct SiteMap {
  std::string path;
  std::vector<SiteFeature> features;
};

/// Reads the map at `path`. Problems go to `diags` (every one found, not only
/// the first); features with errors are left out of the result.
SiteMap loadSiteMap(const std::string& path, const LocalFrame& frame, DiagnosticList& diags);

/// The GeoJSON map at `path` as GDAL's GeoJSON driver writes it with
/// RFC7946=YES: outer rings counter-clockwise, holes clockwise, properties
/// kept, coordinates to 1e-9 degree (0.1 mm). Throws InputError naming the
/// file when it is not a readable GeoJSON map.
std::string geoJsonInRfc7946Orientation(const std::string& path);

/// Grows every polygon of `area` outward by `distance_m` (CGAL offset polygons,
/// approximated by a polygon that contains the exact offset).
Area bufferArea(const Area& area, double distance_m);
/// Everything within distance_m of the polylines (a single vertex is a
/// point), as a polygon that contains the exact round corridor: the union
/// (CGAL, exact) of each segment's Minkowski sum with the circumscribing
/// polygon bufferArea uses.
Area bufferLines(const std::vector<std::vector<Point2>>& lines, double distance_m);

/// Why a text from a site file or map cannot go on a sheet, or "": it must
/// be UTF-8 and hold no control characters (a newline is allowed only where
/// `multi_line`). E.g. "is not UTF-8: save the file as UTF-8".
std::string textProblem(const std::string& text, bool multi_line = false);

}  // namespace dzbrief
