#pragma once
// The site's local metric frame: an azimuthal equidistant projection centred
// on the site origin (north/east metres), built with GDAL/OGR (PROJ).

#include <memory>
#include <string>

class OGRCoordinateTransformation;
class OGRSpatialReference;

namespace dzbrief {

struct GeoPoint {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
};

struct LocalPoint {
  double north = 0.0;
  double east = 0.0;
};

class LocalFrame {
 public:
  /// Throws std::invalid_argument for a non-finite or out-of-range origin.
  explicit LocalFrame(GeoPoint origin);
  ~LocalFrame();
  LocalFrame(const LocalFrame&) = delete;
  LocalFrame& operator=(const LocalFrame&) = delete;

  const GeoPoint& origin() const { return origin_; }
  LocalPoint toLocal(GeoPoint p) const;
  GeoPoint toGeo(LocalPoint p) const;
  /// WGS84 lon/lat in traditional GIS (x = lon, y = lat) order.
  const OGRSpatialReference& geographic() const { return *wgs84_; }
  /// Transform from WGS84 lon/lat to local east/north (x = east, y = north).
  OGRCoordinateTransformation& forward() const { return *forward_; }

 private:
  GeoPoint origin_;
  std::unique_ptr<OGRSpatialReference> wgs84_, local_;
  std::unique_ptr<OGRCoordinateTransformation> forward_, inverse_;
};

/// For a map point read as longitude `lon_deg`, latitude `lat_deg` that is
/// far from `origin` (or no longitude/latitude at all): when the two swapped
/// lie within half a degree of the origin, words saying the map gives
/// latitude first (as many tables and GPS readouts do); else "".
std::string latitudeFirstHint(double lon_deg, double lat_deg, const GeoPoint& origin);

}  // namespace dzbrief
