#include "site/site_map.h"

#include <cpl_error.h>
#include <cpl_string.h>
#include <cpl_vsi.h>
#include <gdal.h>
#include <gdal_utils.h>
#include <ogr_api.h>
#include <ogr_feature.h>
#include <ogr_geometry.h>
#include <ogrsf_frmts.h>

#include <CGAL/Polygon_2_algorithms.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <cstdlib>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/file_io.h"
#include "core/units.h"

namespace dzbrief {

namespace {

const std::set<std::string> kKnownProperties = {"name",     "kind",   "floor_m",  "ceiling_m", "floor_ft", "ceiling_ft",
                                                "reason",   "source", "buffer_m", "buffer_ft", "priority", "off_field"};

std::string fmt(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

// Reads an optional numeric property. Returns false when absent; reports
// wrong types and non-finite values.
bool numberProperty(OGRFeature& f, const char* key, double& out, DiagnosticList& diags, int index,
                    const std::string& name) {
  int i = f.GetFieldIndex(key);
  if (i < 0 || !f.IsFieldSetAndNotNull(i)) return false;
  OGRFieldType type = f.GetFieldDefnRef(i)->GetType();
  if (type == OFTReal || type == OFTInteger || type == OFTInteger64) {
    out = f.GetFieldAsDouble(i);
  } else if (type == OFTString) {
    // GDAL turns a column into strings when features disagree on its type.
    const char* text = f.GetFieldAsString(i);
    char* end = nullptr;
    out = std::strtod(text, &end);
    if (end == text || *end != '\0') {
      diags.error(std::string(key) + " must be a number, not \"" + text + "\"", index, name);
      return false;
    }
  } else {
    diags.error(std::string(key) + " must be a number", index, name);
    return false;
  }
  if (!std::isfinite(out)) {
    diags.error(std::string(key) + " must be finite, not " + fmt(out), index, name);
    return false;
  }
  return true;
}

std::string stringProperty(OGRFeature& f, const char* key) {
  int i = f.GetFieldIndex(key);
  if (i < 0 || !f.IsFieldSetAndNotNull(i)) return {};
  return f.GetFieldAsString(i);
}

// One height bound given in metres or feet, never both.
/// A height or width given as STEM_m or STEM_ft, in metres; `as_written`
/// (when given) gets it in the author's words, e.g. "floor_ft 500".
bool heightBound(OGRFeature& f, const std::string& stem, double& out_m, DiagnosticList& diags, int index,
                 const std::string& name, std::string* as_written = nullptr) {
  double m = 0, ft = 0;
  bool has_m = numberProperty(f, (stem + "_m").c_str(), m, diags, index, name);
  bool has_ft = numberProperty(f, (stem + "_ft").c_str(), ft, diags, index, name);
  if (has_m && has_ft) {
    diags.error("give " + stem + "_m or " + stem + "_ft, not both", index, name);
    return false;
  }
  if (!has_m && !has_ft) return false;
  out_m = has_m ? m : feetToMetres(ft);
  if (as_written) *as_written = stem + (has_m ? "_m " + fmt(m) : "_ft " + fmt(ft));
  if (out_m < 0) {
    diags.error(stem + " must not be negative (" + fmt(has_m ? m : ft) + (has_m ? " m)" : " ft)"), index, name);
    return false;
  }
  return true;
}

// RFC 7946 edges are straight lines in longitude/latitude; in the site's
// azimuthal frame they are slightly curved. Each edge is split in lon/lat,
// by bisection, until the projected midpoint of every piece lies within
// `tolerance` of its chord's midpoint (for a curve of one bend, that is the
// largest gap between curve and chord). Returns the largest gap left.
double densifyRing(OGRSimpleCurve& ring, OGRCoordinateTransformation& forward, double tolerance,
                   size_t min_distinct = 3) {
  struct Node {
    double lon, lat, x, y;
  };
  auto project = [&](double lon, double lat) {
    double x = lon, y = lat;
    forward.Transform(1, &x, &y);
    return Node{lon, lat, x, y};
  };
  double worst = 0.0;
  std::vector<Node> out;
  std::function<void(const Node&, const Node&, int)> split = [&](const Node& a, const Node& b, int depth) {
    const Node m = project((a.lon + b.lon) / 2, (a.lat + b.lat) / 2);
    const double gap = std::hypot(m.x - (a.x + b.x) / 2, m.y - (a.y + b.y) / 2);
    if (gap <= tolerance || depth >= 24) {
      worst = std::max(worst, gap);
      out.push_back(b);
      return;
    }
    split(a, m, depth + 1);
    split(m, b, depth + 1);
  };
  const int n = ring.getNumPoints();
  // A ring of fewer than 3 distinct points (a line of fewer than 2) is left
  // for the checks to call degenerate.
  std::vector<std::pair<double, double>> distinct;
  for (int i = 0; i < n && distinct.size() < min_distinct; ++i)
    if (std::find(distinct.begin(), distinct.end(), std::make_pair(ring.getX(i), ring.getY(i))) == distinct.end())
      distinct.emplace_back(ring.getX(i), ring.getY(i));
  if (distinct.size() < min_distinct) return 0.0;
  Node prev = project(ring.getX(0), ring.getY(0));
  out.push_back(prev);
  for (int i = 1; i < n; ++i) {
    const Node next = project(ring.getX(i), ring.getY(i));
    split(prev, next, 0);
    prev = next;
  }
  if (out.size() == static_cast<size_t>(n)) return worst;  // nothing to add
  ring.setNumPoints(static_cast<int>(out.size()), FALSE);
  for (size_t i = 0; i < out.size(); ++i) ring.setPoint(static_cast<int>(i), out[i].lon, out[i].lat);
  return worst;
}

double densifyPolygon(OGRPolygon& polygon, OGRCoordinateTransformation& forward, double tolerance) {
  double worst = 0.0;
  for (int r = 0; r <= polygon.getNumInteriorRings(); ++r) {
    OGRLinearRing* ring = r == 0 ? polygon.getExteriorRing() : polygon.getInteriorRing(r - 1);
    if (ring) worst = std::max(worst, densifyRing(*ring, forward, tolerance));
  }
  return worst;
}

// Every ring of a (Multi)Polygon, every (Multi)LineString; points need none.
double densifyGeometry(OGRGeometry& geom, OGRCoordinateTransformation& forward, double tolerance) {
  double worst = 0.0;
  switch (wkbFlatten(geom.getGeometryType())) {
    case wkbPolygon:
      return densifyPolygon(*geom.toPolygon(), forward, tolerance);
    case wkbMultiPolygon:
      for (auto* p : *geom.toMultiPolygon()) worst = std::max(worst, densifyPolygon(*p, forward, tolerance));
      return worst;
    case wkbLineString:
      return densifyRing(*geom.toLineString(), forward, tolerance, 2);
    case wkbMultiLineString:
      for (auto* l : *geom.toMultiLineString()) worst = std::max(worst, densifyRing(*l, forward, tolerance, 2));
      return worst;
    default:
      return 0.0;
  }
}

// Converts an OGR ring (already in local east/north) to a CGAL polygon,
// dropping the closing vertex and repeated vertices.
Polygon2 toPolygon(const OGRLinearRing& ring) {
  Polygon2 poly;
  int n = ring.getNumPoints();
  if (n > 1 && ring.getX(0) == ring.getX(n - 1) && ring.getY(0) == ring.getY(n - 1)) --n;
  for (int i = 0; i < n; ++i) {
    Point2 p(ring.getX(i), ring.getY(i));
    if (poly.size() > 0 && *(poly.vertices_end() - 1) == p) continue;
    poly.push_back(p);
  }
  return poly;
}

bool checkRing(const Polygon2& ring, const std::string& what, DiagnosticList& diags, int index,
               const std::string& name) {
  std::vector<Point2> distinct(ring.vertices_begin(), ring.vertices_end());
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  if (distinct.size() < 3) {
    diags.error(what + " is degenerate: it has fewer than 3 distinct vertices", index, name);
    return false;
  }
  for (auto v = ring.vertices_begin(); v != ring.vertices_end(); ++v)
    if (!std::isfinite(v->x()) || !std::isfinite(v->y())) {
      diags.error(what + " has a non-finite coordinate", index, name);
      return false;
    }
  if (!CGAL::is_simple_2(ring.vertices_begin(), ring.vertices_end(), Kernel())) {
    diags.error(what + " is not simple: it intersects itself (CGAL is_simple_2)", index, name);
    return false;
  }
  if (std::abs(ring.area()) < 1.0) {
    diags.error(what + " is degenerate: it encloses less than 1 square metre", index, name);
    return false;
  }
  return true;
}

/// `reoriented` is set when a ring runs against RFC 7946 §3.1.6 (outer
/// rings counter-clockwise, holes clockwise); such rings are read reversed.
bool convertPolygon(const OGRPolygon& poly, std::vector<PolygonWithHoles2>& out, DiagnosticList& diags, int index,
                    const std::string& name, const std::string& part, bool& reoriented) {
  const OGRLinearRing* exterior = poly.getExteriorRing();
  if (!exterior) {
    diags.error(part + "has no outer ring", index, name);
    return false;
  }
  Polygon2 outer = toPolygon(*exterior);
  if (!checkRing(outer, part + "outer ring", diags, index, name)) return false;
  if (outer.is_clockwise_oriented()) {
    outer.reverse_orientation();
    reoriented = true;
  }
  PolygonWithHoles2 pwh(outer);
  for (int h = 0; h < poly.getNumInteriorRings(); ++h) {
    Polygon2 hole = toPolygon(*poly.getInteriorRing(h));
    std::string what = part + "hole " + std::to_string(h + 1);
    if (!checkRing(hole, what, diags, index, name)) return false;
    for (auto v = hole.vertices_begin(); v != hole.vertices_end(); ++v)
      if (outer.bounded_side(*v) != CGAL::ON_BOUNDED_SIDE) {
        diags.error(what + " is not inside the outer ring", index, name);
        return false;
      }
    if (hole.is_counterclockwise_oriented()) {
      hole.reverse_orientation();
      reoriented = true;
    }
    pwh.add_hole(hole);
  }
  out.push_back(pwh);
  return true;
}

// Collects GDAL's messages instead of printing them. The first is the real
// reason ("GeoJSON object too complex"); the last is often only "not
// recognized as a supported file format".
struct GdalMessages {
  std::vector<std::string> messages;
  GdalMessages() {
    CPLPushErrorHandlerEx(collect, this);
    CPLErrorReset();
  }
  ~GdalMessages() { CPLPopErrorHandler(); }
  std::vector<std::string> warnings;  ///< GDAL's warnings, kept apart: they are not why a map failed
  static void CPL_STDCALL collect(CPLErr level, CPLErrorNum, const char* message) {
    if (level < CE_Warning || !message || !*message) return;
    auto* self = static_cast<GdalMessages*>(CPLGetErrorHandlerUserData());
    (level < CE_Failure ? self->warnings : self->messages).push_back(message);
  }
  bool warned(const std::string& part) const {
    return std::any_of(warnings.begin(), warnings.end(),
                       [&](const std::string& w) { return w.find(part) != std::string::npos; });
  }
  std::string reason() const {
    std::string out;
    for (const auto& m : messages)
      if (out.find(m) == std::string::npos) out += (out.empty() ? "" : "; ") + m;
    return out;
  }
};

// The bytes already read (a regular file, size-capped), given to GDAL in
// memory: GDAL then parses exactly what was checked.
struct InMemoryFile {
  std::string name;
  InMemoryFile(const std::string& path, std::string& bytes)
      : name("/vsimem/dzbrief/" + std::to_string(reinterpret_cast<std::uintptr_t>(&bytes)) + "/" +
             std::filesystem::path(path).filename().string()) {
    VSIFCloseL(VSIFileFromMemBuffer(name.c_str(), reinterpret_cast<GByte*>(bytes.data()), bytes.size(), FALSE));
  }
  ~InMemoryFile() { VSIUnlink(name.c_str()); }
};

}  // namespace

std::string textProblem(const std::string& text, bool multi_line) {
  if (!CPLIsUTF8(text.c_str(), static_cast<int>(text.size()))) return "is not UTF-8: save the file as UTF-8";
  for (size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if ((c < 0x20 && !(multi_line && c == '\n')) || c == 0x7F) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "holds a control character (U+%04X at %zu)%s", c, i,
                    c == '\n' ? ": keep it on one line" : "");
      return buf;
    }
  }
  return "";
}

namespace {

// Fields a driver adds to every feature whatever the author wrote: LIBKML's
// placemark elements (the placemark's own <name> arrives as "Name").
const std::set<std::string> kKmlElementFields = {"Name",     "description", "timestamp", "begin",    "end",
                                                 "altitudeMode", "tessellate", "extrude", "visibility",
                                                 "drawOrder", "icon",       "snippet"};

/// The map, or an error in `local` and nullptr. `gdal` collects GDAL's own
/// messages for the whole load (none reach stderr). GeoJSON has one layer;
/// KML has one per folder and GeoPackage one per table: every layer is read.
GDALDatasetUniquePtr openMap(const InMemoryFile& memory, const LocalFrame& frame, const GdalMessages& gdal,
                             DiagnosticList& local) {
  // LIBKML, not GDAL's older KML driver: only LIBKML reads ExtendedData, where
  // a KML map keeps kind, floor_m and the other properties.
  const char* drivers[] = {"GeoJSON", "LIBKML", "GPKG", nullptr};
  GDALDatasetUniquePtr ds(GDALDataset::Open(memory.name.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, drivers));
  if (!ds) {
    const std::string why = gdal.reason();
    std::string ext = std::filesystem::path(memory.name).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    const bool kml = ext == ".kml" || ext == ".kmz";
    const std::string expected = kml               ? "KML/KMZ file"
                                 : ext == ".gpkg" ? "GeoPackage"
                                 : ext == ".geojson" || ext == ".json"
                                     ? "GeoJSON FeatureCollection"
                                     : "map (a GeoJSON FeatureCollection, KML/KMZ or GeoPackage)";
    local.error(kml && !GetGDALDriverManager()->GetDriverByName("LIBKML")
                    ? std::string("KML needs GDAL's LIBKML driver, which this GDAL lacks: export the map as GeoJSON")
                    : "not a readable " + expected + (why.empty() ? std::string() : ": " + why));
    return nullptr;
  }
  if (ds->GetLayerCount() < 1) {
    local.error("the map has no layers");
    return nullptr;
  }
  const char* options[] = {"IGNORE_DATA_AXIS_TO_SRS_AXIS_MAPPING=YES", "CRITERION=EQUIVALENT_EXCEPT_AXIS_ORDER_GEOGCRS",
                           nullptr};
  for (OGRLayer* layer : ds->GetLayers()) {
    const OGRSpatialReference* srs = layer->GetSpatialRef();
    // GDAL gives a GeoJSON layer whose points carry a height (lon, lat, z:
    // Google Earth, GPS and QGIS exports) WGS 84's 3D CRS, EPSG:4979: the
    // same longitudes and latitudes, and the heights are not read.
    bool wgs84_3d = false;
    if (srs && srs->IsGeographic() && srs->GetAxesCount() == 3) {
      OGRSpatialReference flat(*srs);
      wgs84_3d = flat.DemoteTo2D(nullptr) == OGRERR_NONE && flat.IsSame(&frame.geographic(), options);
    }
    if (srs && !wgs84_3d && !srs->IsSame(&frame.geographic(), options)) {
      const char* srs_name = srs->GetName();
      local.error(std::string("coordinates must be WGS84 longitude/latitude (EPSG:4326; RFC 7946 for GeoJSON), not ") +
                  (srs_name ? srs_name : "another CRS") + " (layer '" + layer->GetName() +
                  "'): save the layer in EPSG:4326 (QGIS: Export, Save Features As, CRS EPSG:4326)");
      return nullptr;
    }
  }
  return ds;
}

/// Unknown properties, each reported once for the whole map, naming the
/// first feature that carries it and how many others do.
class UnknownProperties {
 public:
  explicit UnknownProperties(bool kml) : kml_(kml) {}
  void note(OGRFeature& f, int index, const std::string& name) {
    for (int i = 0; i < f.GetFieldCount(); ++i) {
      if (!f.IsFieldSetAndNotNull(i)) continue;
      const std::string field = f.GetFieldDefnRef(i)->GetNameRef();
      if (kKnownProperties.count(field) || field == "Name" || (kml_ && kKmlElementFields.count(field))) continue;
      auto [it, added] = seen_.try_emplace(field, First{index, name, 0});
      if (!added) ++it->second.others;
      if (added) order_.push_back(field);
    }
  }
  void report(DiagnosticList& local) const {
    for (const std::string& field : order_) {
      const First& first = seen_.at(field);
      const std::string others = first.others == 1 ? " (1 other feature has it too)"
                                 : first.others > 1  ? " (" + std::to_string(first.others) + " other features have it too)"
                                                     : "";
      local.warning("unknown property '" + field + "' is ignored" + others +
                        "; known: name, kind, floor_m/_ft, ceiling_m/_ft, reason, source, buffer_m/_ft, priority, "
                        "off_field",
                    first.index, first.name);
    }
  }

 private:
  struct First {
    int index;
    std::string name;
    int others;
  };
  bool kml_;
  std::map<std::string, First> seen_;
  std::vector<std::string> order_;
};

/// A landing area's place in the order of areas: `priority` (a whole number
/// from 1, the main area) and `off_field` (true or false; KML gives text).
void readLandingOrder(OGRFeature& f, SiteFeature& feature, DiagnosticList& local) {
  const int index = feature.index;
  const std::string& name = feature.name;
  const int p = f.GetFieldIndex("priority"), o = f.GetFieldIndex("off_field");
  const bool has_priority = p >= 0 && f.IsFieldSetAndNotNull(p), has_off_field = o >= 0 && f.IsFieldSetAndNotNull(o);
  if (feature.kind != FeatureKind::kLandingArea) {
    if (has_priority || has_off_field) local.warning("\"priority\" and \"off_field\" are for landing areas; ignored", index, name);
    return;
  }
  if (has_priority) {
    const char* text = f.GetFieldAsString(p);
    char* end = nullptr;
    const long v = std::strtol(text, &end, 10);
    if (end == text || *end != '\0' || v < 1 || v > 99)
      local.error(std::string("\"priority\" must be a whole number from 1 (the main area) to 99, not \"") + text + "\"",
                  index, name);
    else
      feature.priority = static_cast<int>(v);
  }
  if (has_off_field) {
    std::string text = f.GetFieldAsString(o);  // GeoJSON booleans read as 1/0, KML's as text
    std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
    if (text == "1" || text == "true" || text == "yes")
      feature.off_field = true;
    else if (!(text == "0" || text == "false" || text == "no"))
      local.error("\"off_field\" must be true or false, not \"" + text + "\"", index, name);
  }
}

/// name, kind, reason, source, the band and the buffer.
void readProperties(OGRFeature& f, SiteFeature& feature, DiagnosticList& local) {
  const int index = feature.index;
  feature.name = stringProperty(f, "name");
  if (feature.name.empty()) feature.name = stringProperty(f, "Name");  // a KML placemark's <name>
  if (feature.name.empty()) local.error("has no name (property \"name\"; in KML, the placemark's name)", index);
  const std::string& name = feature.name;
  const std::string kind = stringProperty(f, "kind");
  if (kind == "landing_area")
    feature.kind = FeatureKind::kLandingArea;
  else if (kind == "no_fly")
    feature.kind = FeatureKind::kNoFly;
  else if (kind.empty())
    local.error("has no kind (property \"kind\": \"landing_area\" or \"no_fly\")", index, name);
  else
    local.error("unknown kind \"" + kind + "\" (use \"landing_area\" or \"no_fly\")", index, name);
  feature.reason = stringProperty(f, "reason");
  feature.source = stringProperty(f, "source");
  for (const auto& [key, text] : {std::pair<const char*, const std::string*>{"name", &feature.name}, {"kind", &kind},
                                  {"reason", &feature.reason}, {"source", &feature.source}})
    if (std::string why = textProblem(*text); !why.empty())
      local.error(std::string("property \"") + key + "\" " + why, index, textProblem(name).empty() ? name : "");

  double floor_m = 0, ceiling_m = 0;
  std::string floor_text, ceiling_text;
  const bool has_floor = heightBound(f, "floor", floor_m, local, index, name, &floor_text);
  const bool has_ceiling = heightBound(f, "ceiling", ceiling_m, local, index, name, &ceiling_text);
  if (feature.kind == FeatureKind::kNoFly) {
    if (has_floor) feature.band.floor_m = floor_m;
    if (has_ceiling) feature.band.ceiling_m = ceiling_m;
    if (has_floor && has_ceiling && floor_m >= ceiling_m)
      local.error(floor_text + " must be below " + ceiling_text + ": swap them, or raise the ceiling", index, name);
  } else if (has_floor || has_ceiling) {
    local.warning("a landing area's floor/ceiling are ignored", index, name);
  }
  double buffer = 0;
  if (heightBound(f, "buffer", buffer, local, index, name)) feature.buffer_m = buffer;
  readLandingOrder(f, feature, local);
}

/// A geometry type as GeoJSON and KML spell it ("LineString"; OGR says "Line String").
std::string typeName(OGRwkbGeometryType type) {
  switch (type) {
    case wkbPoint: return "Point";
    case wkbLineString: return "LineString";
    case wkbPolygon: return "Polygon";
    case wkbMultiPoint: return "MultiPoint";
    case wkbMultiLineString: return "MultiLineString";
    case wkbMultiPolygon: return "MultiPolygon";
    case wkbGeometryCollection: return "GeometryCollection";
    default: return OGRGeometryTypeToName(type);
  }
}

/// A line or a point is a no-fly corridor of its buffer's width: a road, a
/// power line, a mast. Without a buffer it has no area to avoid.
bool lineGeometryUsable(const SiteFeature& feature, const std::string& type, DiagnosticList& local) {
  if (feature.kind != FeatureKind::kNoFly) {
    local.error("a landing area must be a Polygon or MultiPolygon, not a " + type, feature.index, feature.name);
    return false;
  }
  if (!(feature.buffer_m > 0.0)) {
    local.error("a " + type + " has no area: give it a width with \"buffer_m\" (or \"buffer_ft\"), the distance "
                "to keep from it on each side, e.g. \"buffer_m\": 30 for a power line",
                feature.index, feature.name);
    return false;
  }
  return true;
}

/// The vertices of each line (a point is a line of one vertex), in the site frame.
std::vector<std::vector<Point2>> verticesOf(const OGRGeometry& g) {
  std::vector<std::vector<Point2>> out;
  auto line = [&](const OGRSimpleCurve& c) {
    std::vector<Point2> v;
    for (int i = 0; i < c.getNumPoints(); ++i) v.emplace_back(c.getX(i), c.getY(i));
    out.push_back(v);
  };
  switch (wkbFlatten(g.getGeometryType())) {
    case wkbLineString:
      line(*g.toLineString());
      break;
    case wkbMultiLineString:
      for (const auto* l : *g.toMultiLineString()) line(*l);
      break;
    case wkbPoint:
      out.push_back({Point2(g.toPoint()->getX(), g.toPoint()->getY())});
      break;
    case wkbMultiPoint:
      for (const auto* p : *g.toMultiPoint()) out.push_back({Point2(p->getX(), p->getY())});
      break;
    default:
      break;
  }
  return out;
}

/// The feature's polygons in the site frame, densified so that the chords
/// stay within kEdgeToleranceM of the map's edges. A line or a point comes
/// back already widened by its buffer (see SiteFeature::buffered).
std::vector<PolygonWithHoles2> readGeometry(const OGRGeometry* geom, const LocalFrame& frame, SiteFeature& feature,
                                            DiagnosticList& local, bool& reoriented) {
  const int index = feature.index;
  const std::string& name = feature.name;
  std::vector<PolygonWithHoles2> parts;
  if (!geom || geom->IsEmpty()) {
    local.error("has no geometry", index, name);
    return parts;
  }
  std::unique_ptr<OGRGeometry> projected(geom->clone());
  const OGRwkbGeometryType type = wkbFlatten(projected->getGeometryType());
  const bool lines = type == wkbLineString || type == wkbMultiLineString || type == wkbPoint || type == wkbMultiPoint;
  if (type != wkbPolygon && type != wkbMultiPolygon && !lines) {
    local.error(std::string("geometry must be a Polygon, MultiPolygon, LineString or Point, not ") +
                    typeName(type),
                index, name);
    return parts;
  }
  if (lines && !lineGeometryUsable(feature, typeName(type), local)) return parts;
  OGREnvelope env;
  projected->getEnvelope(&env);
  if (!std::isfinite(env.MinX) || !std::isfinite(env.MaxX) || env.MinX < -180 || env.MaxX > 180 || env.MinY < -90 ||
      env.MaxY > 90) {
    local.error("coordinates are not longitude/latitude in degrees" +
                    latitudeFirstHint((env.MinX + env.MaxX) / 2, (env.MinY + env.MaxY) / 2, frame.origin()),
                index, name);
  } else if ((feature.edge_deviation_m = densifyGeometry(*projected, frame.forward(), kEdgeToleranceM)) < 0 ||
             projected->transform(&frame.forward()) != OGRERR_NONE) {
    local.error("GDAL could not project the geometry into the site frame", index, name);
  } else if (lines) {
    parts = bufferLines(verticesOf(*projected), feature.buffer_m).parts();
  } else if (type == wkbPolygon) {
    convertPolygon(*projected->toPolygon(), parts, local, index, name, "", reoriented);
  } else {
    const OGRMultiPolygon* multi = projected->toMultiPolygon();
    for (int p = 0; p < multi->getNumGeometries(); ++p)
      convertPolygon(*multi->getGeometryRef(p), parts, local, index, name, "part " + std::to_string(p + 1) + " ",
                     reoriented);
  }
  return parts;
}

/// The feature's geometry, with a KML MultiGeometry (a GeometryCollection)
/// of one kind made the matching Multi* type; nullptr when there is none.
std::unique_ptr<OGRGeometry> singleKindGeometry(const OGRGeometry* geom, const SiteFeature& feature,
                                                DiagnosticList& local) {
  if (!geom) return nullptr;
  std::unique_ptr<OGRGeometry> out(geom->clone());
  if (wkbFlatten(out->getGeometryType()) != wkbGeometryCollection) return out;
  std::set<OGRwkbGeometryType> kinds;
  for (const OGRGeometry* part : *out->toGeometryCollection()) {
    const OGRwkbGeometryType t = wkbFlatten(part->getGeometryType());
    kinds.insert(t == wkbMultiPolygon ? wkbPolygon : t == wkbMultiLineString ? wkbLineString
                                                   : t == wkbMultiPoint      ? wkbPoint
                                                                             : t);
  }
  if (kinds.size() != 1) {
    local.error("a geometry collection (KML MultiGeometry) must hold one kind of geometry: split its polygons, "
                "lines and points into features of their own",
                feature.index, feature.name);
    return nullptr;
  }
  switch (*kinds.begin()) {
    case wkbPolygon:
      return std::unique_ptr<OGRGeometry>(OGRGeometryFactory::forceToMultiPolygon(out.release()));
    case wkbLineString:
      return std::unique_ptr<OGRGeometry>(OGRGeometryFactory::forceToMultiLineString(out.release()));
    case wkbPoint:
      return std::unique_ptr<OGRGeometry>(OGRGeometryFactory::forceToMultiPoint(out.release()));
    default:
      return out;  // readGeometry names the type it cannot use
  }
}

bool isLineOrPoint(const OGRGeometry* g) {
  if (!g) return false;
  const OGRwkbGeometryType t = wkbFlatten(g->getGeometryType());
  return t == wkbLineString || t == wkbMultiLineString || t == wkbPoint || t == wkbMultiPoint;
}

bool errorsSince(const DiagnosticList& list, size_t first) {
  for (size_t k = first; k < list.items().size(); ++k)
    if (list.items()[k].severity == Diagnostic::Severity::kError) return true;
  return false;
}

/// " (so does 1 more feature)", " (so do 3 more features)".
std::string moreFeatures(size_t n) {
  return n == 1 ? " (so does 1 more feature)" : " (so do " + std::to_string(n) + " more features)";
}

/// The features of a GeoJSON map with a polygon ring whose last point is not
/// its first: (index, name). GDAL closes such a ring and says only "Non closed
/// ring detected", naming no feature; the map's own JSON names them. Empty if
/// the text is not JSON that nlohmann reads.
std::vector<std::pair<int, std::string>> unclosedRingFeatures(const std::string& text) {
  std::vector<std::pair<int, std::string>> out;
  const nlohmann::json doc = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!doc.is_object() || !doc.contains("features") || !doc["features"].is_array()) return out;
  auto ringOpen = [](const nlohmann::json& ring) { return ring.is_array() && ring.size() >= 2 && ring.front() != ring.back(); };
  auto polygonOpen = [&](const nlohmann::json& rings) {
    return rings.is_array() && std::any_of(rings.begin(), rings.end(), ringOpen);
  };
  int index = 0;
  for (const nlohmann::json& f : doc["features"]) {
    const nlohmann::json* g = f.is_object() && f.contains("geometry") ? &f["geometry"] : nullptr;
    bool open = false;
    if (g && g->is_object() && g->contains("coordinates")) {
      const nlohmann::json& c = (*g)["coordinates"];
      const std::string type = g->contains("type") && (*g)["type"].is_string() ? (*g)["type"].get<std::string>() : "";
      if (type == "Polygon") open = polygonOpen(c);
      if (type == "MultiPolygon" && c.is_array()) open = std::any_of(c.begin(), c.end(), polygonOpen);
    }
    if (open) {
      const nlohmann::json* props = f.contains("properties") && f["properties"].is_object() ? &f["properties"] : nullptr;
      out.emplace_back(index, props && props->contains("name") && (*props)["name"].is_string()
                                  ? (*props)["name"].get<std::string>()
                                  : std::string());
    }
    ++index;
  }
  return out;
}

}  // namespace

SiteMap loadSiteMap(const std::string& path, const LocalFrame& frame, DiagnosticList& diags) {
  static const bool registered = (GDALAllRegister(), true);
  (void)registered;
  SiteMap map;
  map.path = path;
  DiagnosticList local(path);
  std::string text, why_not;
  if (!readTextFile(path, text, why_not, 64u << 20)) {  // missing, a directory, too large
    local.error(why_not.substr(why_not.find(": ") + 2));
    diags.append(local);
    return map;
  }
  GdalMessages gdal;
  const InMemoryFile memory(path, text);
  GDALDatasetUniquePtr ds = openMap(memory, frame, gdal, local);
  if (!ds) {
    diags.append(local);
    return map;
  }
  const bool kml = std::string(ds->GetDriverName()) == "LIBKML";
  UnknownProperties unknown(kml);
  std::vector<std::pair<int, std::string>> reoriented;  // features whose rings run against RFC 7946
  int index = -1;
  for (OGRLayer* layer : ds->GetLayers()) {
    layer->ResetReading();
    for (auto& f : *layer) {
      const size_t diagnostics_before = local.items().size();
      SiteFeature feature;
      feature.index = ++index;
      readProperties(*f, feature, local);
      unknown.note(*f, feature.index, feature.name);
      std::unique_ptr<OGRGeometry> geometry = singleKindGeometry(f->GetGeometryRef(), feature, local);
      if (f->GetGeometryRef() && !geometry) continue;  // a mixed collection, already reported
      bool against_rfc7946 = false;
      const std::vector<PolygonWithHoles2> parts = readGeometry(geometry.get(), frame, feature, local, against_rfc7946);
      if (against_rfc7946) reoriented.emplace_back(feature.index, feature.name);
      if (errorsSince(local, diagnostics_before)) continue;
      feature.drawn = Area(parts);
      feature.buffered = isLineOrPoint(geometry.get());
      // A no-fly area grows by what its chords may cut off (deviations below
      // 0.1 mm, from short edges, are left: far below any map's precision).
      const double grow = feature.kind == FeatureKind::kNoFly
                              ? (feature.buffered ? 0.0 : feature.buffer_m) +
                                    (feature.edge_deviation_m > 1e-4 ? feature.edge_deviation_m : 0.0)
                              : 0.0;
      feature.area = grow > 0 ? bufferArea(feature.drawn, grow) : feature.drawn;
      map.features.push_back(std::move(feature));
    }
  }
  unknown.report(local);
  // KML and GeoPackage set no orientation rule; GeoJSON does.
  if (!reoriented.empty() && std::string(ds->GetDriverName()) == "GeoJSON") {
    const size_t others = reoriented.size() - 1;
    local.warning("its outer rings run clockwise (or holes counter-clockwise), against RFC 7946 section 3.1.6" +
                      (others ? moreFeatures(others) : std::string()) +
                      "; dzbrief reads them either way, but other tools may not: `dzbrief site check SITE "
                      "--fix-orientation NEW.geojson` writes a copy in RFC 7946 orientation",
                  reoriented.front().first, reoriented.front().second);
  }
  if (std::string(ds->GetDriverName()) == "GeoJSON" && gdal.warned("Non closed ring")) {
    const std::vector<std::pair<int, std::string>> open = unclosedRingFeatures(text);
    const std::string others = open.size() > 1 ? moreFeatures(open.size() - 1) : std::string();
    local.warning("a polygon ring is not closed: its last point is not its first, as RFC 7946 section 3.1.6 "
                  "requires" + others + ". It is read closed by a straight edge back to its first point; check "
                  "that no corner is missing, and repeat the first point at the end",
                  open.empty() ? -1 : open.front().first, open.empty() ? std::string() : open.front().second);
  }
  if (index < 0)
    local.error(std::string(ds->GetDriverName()) == "GeoJSON" ? "the FeatureCollection has no features" : "the map has no features");
  diags.append(local);
  return map;
}

std::vector<std::vector<int>> landingAreaGroups(const std::vector<SiteFeature>& features) {
  std::map<std::pair<bool, int>, std::vector<int>> ordered;  // (off field, priority) -> indices
  for (size_t i = 0; i < features.size(); ++i)
    if (features[i].kind == FeatureKind::kLandingArea)
      ordered[{features[i].off_field, features[i].priority}].push_back(static_cast<int>(i));
  std::vector<std::vector<int>> groups;
  for (auto& [rank, indices] : ordered) groups.push_back(std::move(indices));
  return groups;
}

std::string geoJsonInRfc7946Orientation(const std::string& path) {
  static const bool registered = (GDALAllRegister(), true);
  (void)registered;
  std::string text, why_not;
  if (!readTextFile(path, text, why_not, 64u << 20)) throw InputError(why_not);
  GdalMessages gdal;
  const InMemoryFile memory(path, text);
  const char* drivers[] = {"GeoJSON", nullptr};
  GDALDatasetUniquePtr in(GDALDataset::Open(memory.name.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, drivers));
  if (!in)
    throw InputError(path + ": --fix-orientation rewrites GeoJSON maps only (KML and GeoPackage set no ring "
                            "orientation): " + (gdal.reason().empty() ? "not a GeoJSON FeatureCollection" : gdal.reason()));
  // GDAL's own writer does the orienting (RFC7946=YES); only the precision is ours.
  const char* argv[] = {"-f", "GeoJSON", "-lco", "RFC7946=YES", "-lco", "COORDINATE_PRECISION=9", nullptr};
  GDALVectorTranslateOptions* options = GDALVectorTranslateOptionsNew(const_cast<char**>(argv), nullptr);
  const std::string out_name = memory.name + ".rfc7946.geojson";
  GDALDatasetH source = GDALDataset::ToHandle(in.get());
  int usage_error = 0;
  GDALDatasetH out = GDALVectorTranslate(out_name.c_str(), nullptr, 1, &source, options, &usage_error);
  GDALVectorTranslateOptionsFree(options);
  if (!out) throw InputError(path + ": GDAL could not rewrite the map: " + gdal.reason());
  GDALClose(out);
  vsi_l_offset size = 0;
  GByte* bytes = VSIGetMemFileBuffer(out_name.c_str(), &size, TRUE);  // TRUE: the buffer is ours to free
  std::string result(reinterpret_cast<const char*>(bytes), static_cast<size_t>(size));
  CPLFree(bytes);
  return result;
}

}  // namespace dzbrief
