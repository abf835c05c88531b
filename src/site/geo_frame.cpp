#include "site/geo_frame.h"

#include <fmt/format.h>
#include <ogr_spatialref.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace dzbrief {

LocalFrame::LocalFrame(GeoPoint origin)
    : origin_(origin), wgs84_(std::make_unique<OGRSpatialReference>()), local_(std::make_unique<OGRSpatialReference>()) {
  if (!std::isfinite(origin.lat_deg) || !std::isfinite(origin.lon_deg) || std::abs(origin.lat_deg) > 89.0 ||
      std::abs(origin.lon_deg) > 180.0)
    throw std::invalid_argument("site origin must be a finite latitude within +-89 deg and longitude within +-180 deg");
  wgs84_->SetWellKnownGeogCS("WGS84");
  wgs84_->SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  std::ostringstream proj;
  proj.precision(12);
  proj << "+proj=aeqd +lat_0=" << origin.lat_deg << " +lon_0=" << origin.lon_deg
       << " +x_0=0 +y_0=0 +datum=WGS84 +units=m +no_defs";
  if (local_->importFromProj4(proj.str().c_str()) != OGRERR_NONE)
    throw std::runtime_error("GDAL could not build the local frame: " + proj.str());
  local_->SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  forward_.reset(OGRCreateCoordinateTransformation(wgs84_.get(), local_.get()));
  inverse_.reset(OGRCreateCoordinateTransformation(local_.get(), wgs84_.get()));
  if (!forward_ || !inverse_) throw std::runtime_error("GDAL could not transform to the local frame");
}

LocalFrame::~LocalFrame() = default;

LocalPoint LocalFrame::toLocal(GeoPoint p) const {
  double x = p.lon_deg, y = p.lat_deg;
  if (!forward_->Transform(1, &x, &y)) throw std::runtime_error("GDAL could not project a point");
  return {y, x};
}

GeoPoint LocalFrame::toGeo(LocalPoint p) const {
  double x = p.east, y = p.north;
  if (!inverse_->Transform(1, &x, &y)) throw std::runtime_error("GDAL could not unproject a point");
  return {y, x};
}

std::string latitudeFirstHint(double lon_deg, double lat_deg, const GeoPoint& origin) {
  if (!(std::abs(lon_deg - origin.lat_deg) < 0.5 && std::abs(lat_deg - origin.lon_deg) < 0.5)) return "";
  return fmt::format(": its coordinates read as longitude {:.4f}, latitude {:.4f}; swapped they are by the origin, so "
                     "the map gives latitude first. GeoJSON, KML and GDAL want longitude first: [lon, lat]",
                     lon_deg, lat_deg);
}

}  // namespace dzbrief
