#include "render/site_layer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include <fmt/format.h>

#include "core/units.h"
#include "render/canvas.h"

namespace dzbrief {

const Rgb kLandingColour{0.20, 0.65, 0.25};
const Rgb kGroundVolumeColour{0.85, 0.15, 0.10};
const Rgb kAloftVolumeColour{0.55, 0.25, 0.75};

MapFrame MapFrame::fit(double x, double y, double w, double h, double north_min, double north_max, double east_min,
                       double east_max) {
  MapFrame f;
  f.x = x;
  f.y = y;
  f.w = w;
  f.h = h;
  f.centre_north = (north_min + north_max) / 2;
  f.centre_east = (east_min + east_max) / 2;
  double span_n = std::max(north_max - north_min, 50.0) * 1.08;
  double span_e = std::max(east_max - east_min, 50.0) * 1.08;
  f.px_per_m = std::min(w / span_e, h / span_n);
  return f;
}

namespace {
std::string height(double m) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.0f ft (%.0f m)", metresToFeet(m), m);
  return buf;
}

// Vertices closer than a fifth of a pixel to the last one drawn are skipped:
// a 100,000-vertex outline then costs what its few thousand visible corners do.
void tracePolygon(cairo_t* cr, const MapFrame& f, const Polygon2& p) {
  constexpr double kMinStepPx = 0.2;
  double last_x = 0, last_y = 0;
  bool first = true;
  for (auto v = p.vertices_begin(); v != p.vertices_end(); ++v) {
    const double x = f.px(v->x()), y = f.py(v->y());
    if (first) {
      cairo_move_to(cr, x, y);
    } else if (std::abs(x - last_x) >= kMinStepPx || std::abs(y - last_y) >= kMinStepPx) {
      cairo_line_to(cr, x, y);
    } else {
      continue;
    }
    last_x = x;
    last_y = y;
    first = false;
  }
  cairo_close_path(cr);
}

void traceArea(cairo_t* cr, const MapFrame& f, const Area& a) {
  for (const auto& part : a.parts()) {
    tracePolygon(cr, f, part.outer_boundary());
    for (auto h = part.holes_begin(); h != part.holes_end(); ++h) tracePolygon(cr, f, *h);
  }
}
}  // namespace

std::string bandLabel(const AltitudeBand& band) {
  if (band.floor_m <= 0 && band.unlimited()) return "all altitudes";
  if (band.floor_m <= 0) return "SFC to " + height(band.ceiling_m);
  if (band.unlimited()) return "above " + height(band.floor_m);
  return height(band.floor_m) + " to " + height(band.ceiling_m);
}

void siteExtent(const Site& site, double out[4]) {
  out[0] = out[2] = 1e300;
  out[1] = out[3] = -1e300;
  for (const auto& f : site.map.features) {
    const auto& b = f.area.bbox();
    out[0] = std::min(out[0], b.ymin());
    out[1] = std::max(out[1], b.ymax());
    out[2] = std::min(out[2], b.xmin());
    out[3] = std::max(out[3], b.xmax());
  }
}

void drawSiteLayer(cairo_t* cr, const MapFrame& f, const Site& site, bool with_labels) {
  cairo_save(cr);
  cairo_rectangle(cr, f.x, f.y, f.w, f.h);
  cairo_clip(cr);
  setColour(cr, {0.96, 0.95, 0.90});
  cairo_paint(cr);
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_EVEN_ODD);
  // Volumes first, landing areas on top.
  for (int pass = 0; pass < 2; ++pass)
    for (const auto& feat : site.map.features) {
      bool landing = feat.kind == FeatureKind::kLandingArea;
      if (landing != (pass == 1)) continue;
      Rgb c = landing ? kLandingColour : feat.band.floor_m > 0 ? kAloftVolumeColour : kGroundVolumeColour;
      if (!landing && feat.buffer_m > 0) {  // the buffered volume the planner uses, lightly
        traceArea(cr, f, feat.area);
        setColour(cr, c, 0.12);
        cairo_fill_preserve(cr);
        setColour(cr, c, 0.5);
        cairo_set_line_width(cr, 1.0);
        double dash[] = {6, 4};
        cairo_set_dash(cr, dash, 2, 0);
        cairo_stroke(cr);
        cairo_set_dash(cr, nullptr, 0, 0);
      }
      traceArea(cr, f, feat.drawn);
      setColour(cr, c, landing ? 0.55 : 0.30);
      cairo_fill_preserve(cr);
      setColour(cr, c);
      cairo_set_line_width(cr, 2.0);
      cairo_stroke(cr);
    }
  cairo_restore(cr);
  if (with_labels) {
    LabelPlacer placer(f);
    avoidFeatureEdges(placer, f, site);
    drawFeatureLabels(cr, f, site, placer);
  }
  setColour(cr, {0.2, 0.2, 0.2});
  cairo_set_line_width(cr, 1.5);
  cairo_rectangle(cr, f.x, f.y, f.w, f.h);
  cairo_stroke(cr);
}

LabelPlacer::LabelPlacer(const MapFrame& frame)
    : frame_(frame),
      cols_(std::max(1, static_cast<int>(std::ceil(frame.w / kCell)))),
      rows_(std::max(1, static_cast<int>(std::ceil(frame.h / kCell)))),
      cells_(static_cast<size_t>(cols_) * rows_) {}

bool LabelPlacer::cellRange(const PageBox& b, int& c0, int& c1, int& r0, int& r1) const {
  c0 = std::max(0, static_cast<int>(std::floor((b.x - frame_.x) / kCell)));
  c1 = std::min(cols_ - 1, static_cast<int>(std::floor((b.x + b.w - frame_.x) / kCell)));
  r0 = std::max(0, static_cast<int>(std::floor((b.y - frame_.y) / kCell)));
  r1 = std::min(rows_ - 1, static_cast<int>(std::floor((b.y + b.h - frame_.y) / kCell)));
  return c0 <= c1 && r0 <= r1;
}

void LabelPlacer::avoid(double x, double y) {
  int c0, c1, r0, r1;
  if (!std::isfinite(x) || !std::isfinite(y) || !cellRange({x, y, 0, 0}, c0, c1, r0, r1)) return;  // off the map
  cells_[static_cast<size_t>(r0) * cols_ + c0].marks.push_back({x, y});
}

void LabelPlacer::occupy(const PageBox& b) {
  boxes_.push_back(b);
  seen_.push_back(0);
  int c0, c1, r0, r1;
  if (!cellRange(b, c0, c1, r0, r1)) return;
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c) cells_[static_cast<size_t>(r) * cols_ + c].boxes.push_back(boxes_.size() - 1);
}

PageBox LabelPlacer::best(const std::vector<PageBox>& candidates, double& best_penalty) {
  PageBox best;
  best_penalty = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < candidates.size(); ++i) {
    const PageBox& c = candidates[i];
    double penalty = 0.5 * static_cast<double>(i);
    if (c.x < frame_.x || c.y < frame_.y || c.x + c.w > frame_.x + frame_.w || c.y + c.h > frame_.y + frame_.h)
      penalty += 1e6;
    int c0, c1, r0, r1;
    if (cellRange(c, c0, c1, r0, r1)) {
      ++query_;
      for (int r = r0; r <= r1; ++r)
        for (int col = c0; col <= c1; ++col) {
          const Cell& cell = cells_[static_cast<size_t>(r) * cols_ + col];
          for (size_t k : cell.boxes)
            if (seen_[k] != query_) {
              seen_[k] = query_;
              if (c.overlaps(boxes_[k])) penalty += kOverlapPenalty;
            }
          for (const Mark& m : cell.marks)
            if (c.contains(m.x, m.y)) penalty += 20;
        }
    }
    if (penalty < best_penalty) {
      best_penalty = penalty;
      best = c;
    }
  }
  return best;
}

PageBox LabelPlacer::place(const std::vector<PageBox>& candidates) {
  double penalty = 0;
  const PageBox b = best(candidates, penalty);
  occupy(b);
  return b;
}

std::optional<PageBox> LabelPlacer::placeIfClear(const std::vector<PageBox>& candidates) {
  double penalty = 0;
  const PageBox b = best(candidates, penalty);
  if (penalty >= kOverlapPenalty) return std::nullopt;
  occupy(b);
  return b;
}

void avoidFeatureEdges(LabelPlacer& placer, const MapFrame& f, const Site& site) {
  for (const auto& feat : site.map.features)
    for (const auto& part : feat.drawn.parts())
      for (auto e = part.outer_boundary().edges_begin(); e != part.outer_boundary().edges_end(); ++e) {
        const double x0 = f.px(e->source().x()), y0 = f.py(e->source().y());
        const double x1 = f.px(e->target().x()), y1 = f.py(e->target().y());
        const int steps = 1 + static_cast<int>(std::hypot(x1 - x0, y1 - y0) / 6.0);
        for (int i = 0; i < steps; ++i) placer.avoid(x0 + (x1 - x0) * i / steps, y0 + (y1 - y0) * i / steps);
      }
}

/// "LANDING AREA", "ALTERNATE 2" or "OFF-FIELD": the area's place in the order of areas.
std::string landingLabel(const SiteFeature& area) {
  if (area.off_field) return "OFF-FIELD";
  return area.priority > 1 ? "ALTERNATE " + std::to_string(area.priority) : "LANDING AREA";
}

// A label for each cluster: a pilot who sees a second farm building far
// from the first, unlabelled, had to guess its band.
std::vector<Area> labelClusters(const MapFrame& f, const Area& drawn, double label_width_px) {
  constexpr size_t kMaxLabelledClusters = 4;
  const auto& parts = drawn.parts();
  if (parts.size() < 2) return {};
  const double gap_m = label_width_px / f.px_per_m;
  // Single-link clustering of the parts' boxes, grown by the gap (a feature
  // has few parts; quadratic is fine).
  std::vector<size_t> cluster(parts.size());
  for (size_t i = 0; i < parts.size(); ++i) cluster[i] = i;
  auto near = [&](size_t i, size_t j) {
    const CGAL::Bbox_2 a = parts[i].outer_boundary().bbox(), b = parts[j].outer_boundary().bbox();
    return a.xmin() - gap_m <= b.xmax() && b.xmin() - gap_m <= a.xmax() && a.ymin() - gap_m <= b.ymax() &&
           b.ymin() - gap_m <= a.ymax();
  };
  for (bool merged = true; merged;) {
    merged = false;
    for (size_t i = 0; i < parts.size(); ++i)
      for (size_t j = i + 1; j < parts.size(); ++j)
        if (cluster[i] != cluster[j] && near(i, j)) {
          const size_t from = std::max(cluster[i], cluster[j]), to = std::min(cluster[i], cluster[j]);
          for (size_t& c : cluster)
            if (c == from) c = to;
          merged = true;
        }
  }
  std::vector<size_t> ids(cluster);
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  if (ids.size() < 2 || ids.size() > kMaxLabelledClusters) return {};
  std::vector<Area> out;
  for (size_t id : ids) {
    std::vector<PolygonWithHoles2> members;
    for (size_t i = 0; i < parts.size(); ++i)
      if (cluster[i] == id) members.push_back(parts[i]);
    out.emplace_back(std::move(members));
  }
  return out;
}

size_t drawFeatureLabels(cairo_t* cr, const MapFrame& f, const Site& site, LabelPlacer& placer) {
  constexpr double kMinLabelledPx = 6.0;
  constexpr size_t kMaxLabelVertices = 64;
  size_t unlabelled = 0;
  const double size = std::clamp(f.w / 90.0, 10.0, 15.0);
  const double width = size * 17, height = size * 2.8;
  // Candidate centres inside the feature, spread between its centroid and
  // its vertices; no-fly labels prefer points far from the landing areas
  // (long runways otherwise label over the landing area).
  std::vector<Point2> landing;
  for (const auto& feat : site.map.features)
    if (feat.kind == FeatureKind::kLandingArea) landing.push_back(feat.drawn.centroid());
  auto boxAt = [&](const Point2& c) { return PageBox{f.px(c.x()) - width / 2, f.py(c.y()) - height / 2, width, height}; };
  cairo_save(cr);
  // One label for each cluster of a feature's parts (labelClusters); `drawn`
  // the cluster's. Whether it got one.
  auto labelOne = [&](const SiteFeature& feat, const Area& drawn) -> bool {
    const bool is_landing = feat.kind == FeatureKind::kLandingArea;
    const auto& bb = drawn.bbox();
    const double left = f.px(bb.xmin()), right = f.px(bb.xmax()), top = f.py(bb.ymax()), bottom = f.py(bb.ymin());
    if (!is_landing && right - left < kMinLabelledPx && bottom - top < kMinLabelledPx)
      return false;  // too small to read a label against
    const Point2 c = drawn.centroid();
    std::vector<std::pair<double, Point2>> points{{is_landing ? 1e300 : 0.0, c}};
    for (const auto& part : drawn.parts()) {
      // At most kMaxLabelVertices vertices per outline, evenly spread: a
      // detailed outline gives no better label places, only more work.
      // Spread from the part's own middle: a feature of distant parts (two
      // fences) has its centroid in neither.
      const auto& outer = part.outer_boundary();
      double mx = 0, my = 0;
      for (const Point2& v : outer.vertices()) mx += v.x() / outer.size(), my += v.y() / outer.size();
      const Point2 mid = drawn.parts().size() > 1 ? Point2(mx, my) : c;
      const size_t stride = std::max<size_t>(1, outer.size() / kMaxLabelVertices);
      for (size_t vi = 0; vi < outer.size(); vi += stride)
        for (int k = mid == c ? 1 : 0; k <= 8; ++k) {
          const Point2& v = outer[vi];
          Point2 q(mid.x() + (v.x() - mid.x()) * k / 10.0, mid.y() + (v.y() - mid.y()) * k / 10.0);
          if (!drawn.contains(q.y(), q.x())) continue;
          double gap = 1e300;
          if (!is_landing)
            for (const auto& t : landing) gap = std::min(gap, std::hypot(q.x() - t.x(), q.y() - t.y()));
          points.push_back({is_landing ? -k : gap, q});
        }
    }
    std::stable_sort(points.begin(), points.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    std::vector<PageBox> inside, beside;
    for (const auto& p : points) inside.push_back(boxAt(p.second));
    // A small landing area is labelled beside it (with a leader) rather
    // than over the final approach; a no-fly feature smaller than its
    // label, beside it first, so that the label does not hide the very
    // outline a pilot must keep clear of (Prairie Strip's farm buildings).
    // (Every part smaller than the label both ways: a runway's length
    // shows either side of a label over it, a building's outline does not.)
    const bool smaller_than_label =
        std::all_of(drawn.parts().begin(), drawn.parts().end(), [&](const PolygonWithHoles2& part) {
          const CGAL::Bbox_2 pb = part.outer_boundary().bbox();
          return (pb.xmax() - pb.xmin()) * f.px_per_m < width && (pb.ymax() - pb.ymin()) * f.px_per_m < 2 * height;
        });
    if (is_landing || smaller_than_label) {
      const double cx = f.px(c.x()) - width / 2, cy = f.py(c.y()) - height / 2;
      for (double d : {8.0, 40.0}) {
        beside.push_back({right + d, cy, width, height});
        beside.push_back({left - d - width, cy, width, height});
        beside.push_back({cx, top - d - height, width, height});
        beside.push_back({cx, bottom + d, width, height});
      }
      for (double d : {8.0, 40.0})  // and off its corners
        for (const PageBox& corner : {PageBox{right + d, top - d - height, width, height},
                                      PageBox{left - d - width, top - d - height, width, height},
                                      PageBox{right + d, bottom + d, width, height},
                                      PageBox{left - d - width, bottom + d, width, height}})
          beside.push_back(corner);
    }
    const std::vector<PageBox>& first = is_landing ? inside : beside;
    const std::vector<PageBox>& then = is_landing ? beside : inside;
    std::vector<PageBox> candidates(first);
    candidates.insert(candidates.end(), then.begin(), then.end());
    const PageBox b = placer.place(candidates);
    if (b.x > right || b.x + b.w < left || b.y > bottom || b.y + b.h < top) {
      setColour(cr, is_landing ? Rgb{0.1, 0.3, 0.1} : Rgb{0.6, 0.1, 0.1});
      cairo_set_line_width(cr, 1.5);
      // From the label to a landing area's centre; to the nearest point of
      // a no-fly feature's box (a runway's end, a building's side), so
      // that the leader does not run along the feature.
      const double lx = std::clamp(f.px(c.x()), b.x, b.x + b.w), ly = std::clamp(f.py(c.y()), b.y, b.y + b.h);
      cairo_move_to(cr, lx, ly);
      cairo_line_to(cr, is_landing ? f.px(c.x()) : std::clamp(lx, left, right),
                    is_landing ? f.py(c.y()) : std::clamp(ly, top, bottom));
      cairo_stroke(cr);
    }
    cairo_set_source_rgba(cr, 1, 1, 1, 0.8);
    cairo_rectangle(cr, b.x, b.y, b.w, b.h);
    cairo_fill(cr);
    setColour(cr, {0.1, 0.1, 0.1});
    // The name on one line, cut with an ellipsis: a long one would spill
    // out of its box over the plan's own labels (the summary's clearances
    // and the warnings name the feature in full). What the feature is, our
    // own short text, is never cut.
    const double name_h = drawTextLine(cr, b.x, b.y + size * 0.1, feat.name, size, is_landing, width, Align::kCentre);
    drawText(cr, b.x, b.y + size * 0.1 + name_h, is_landing ? landingLabel(feat) : "NO FLY " + bandLabel(feat.band),
             size, is_landing, Align::kCentre, width);
    return true;
  };
  for (int pass = 0; pass < 2; ++pass)  // landing areas first: their labels matter most
    for (const auto& feat : site.map.features) {
      if ((feat.kind == FeatureKind::kLandingArea) != (pass == 0)) continue;
      const std::vector<Area> clusters = labelClusters(f, feat.drawn, width);
      bool labelled = clusters.empty() && labelOne(feat, feat.drawn);
      for (const Area& cluster : clusters) labelled = labelOne(feat, cluster) || labelled;
      if (!labelled) ++unlabelled;  // a feature, not a part: the count says how many names the sheet lacks
    }
  if (unlabelled > 0) {
    setColour(cr, {0.2, 0.2, 0.2});
    drawTextLine(cr, f.x + f.w / 4, f.y + f.h - 22,
                 fmt::format("{} no-fly feature{} too small to label at this scale", unlabelled, unlabelled == 1 ? "" : "s"),
                 13, false, f.w / 2, Align::kCentre);
  }
  cairo_restore(cr);
  return unlabelled;
}

void drawNorthArrow(cairo_t* cr, double x, double y, double size) {
  cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
  cairo_arc(cr, x, y + size * 0.55, size * 0.75, 0, 2 * kPi);
  cairo_fill(cr);
  setColour(cr, {0.1, 0.1, 0.1});
  cairo_move_to(cr, x, y);
  cairo_line_to(cr, x + size * 0.3, y + size);
  cairo_line_to(cr, x, y + size * 0.75);
  cairo_close_path(cr);
  cairo_fill(cr);
  cairo_move_to(cr, x, y);
  cairo_line_to(cr, x - size * 0.3, y + size);
  cairo_line_to(cr, x, y + size * 0.75);
  cairo_close_path(cr);
  cairo_set_line_width(cr, 1.5);
  cairo_stroke(cr);
  drawText(cr, x, y + size * 1.0, "N", size * 0.45, true, Align::kCentre);
}

void drawScaleBar(cairo_t* cr, const MapFrame& f, double x, double y) {
  // The largest round length that fits in a fifth of the map.
  double target = f.w / 5 / f.px_per_m, length = 10;
  for (double c : {10, 20, 50, 100, 200, 250, 500, 1000, 2000, 5000})
    if (c <= target) length = c;
  double px = length * f.px_per_m;
  cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
  cairo_rectangle(cr, x - 8, y - 24, px + 16, 52);
  cairo_fill(cr);
  for (int i = 0; i < 4; ++i) {
    setColour(cr, i % 2 ? Rgb{1, 1, 1} : Rgb{0.1, 0.1, 0.1});
    cairo_rectangle(cr, x + px * i / 4, y, px / 4, 8);
    cairo_fill(cr);
  }
  setColour(cr, {0.1, 0.1, 0.1});
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, x, y, px, 8);
  cairo_stroke(cr);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.0f m  (%.0f ft)", length, metresToFeet(length));
  drawText(cr, x + px / 2, y - 22, buf, 13, false, Align::kCentre);
  drawText(cr, x, y + 10, "0", 11);
}

MapFrame siteRenderFrame(const Site& site, int width, int height) {
  double ext[4];
  siteExtent(site, ext);
  return MapFrame::fit(20, 80, width - 40, height - 100, ext[0], ext[1], ext[2], ext[3]);
}

std::string renderSitePng(const Site& site, int width, int height) {
  return renderPng(width, height, [&](cairo_t* cr) {
    setColour(cr, {0.1, 0.1, 0.1});
    drawText(cr, 20, 14, site.name + " - site map", 26, true);
    drawText(cr, 20, 50, "Heights above the landing area (field elevation " +
                             std::to_string(static_cast<int>(std::lround(metresToFeet(site.field_elevation_m)))) +
                             " ft MSL). Dashed: the lateral safety buffer the planner uses.", 15);
    const MapFrame f = siteRenderFrame(site, width, height);
    drawSiteLayer(cr, f, site);
    drawNorthArrow(cr, f.x + f.w - 50, f.y + 20, 50);
    drawScaleBar(cr, f, f.x + 30, f.y + f.h - 40);
  });
}

}  // namespace dzbrief
