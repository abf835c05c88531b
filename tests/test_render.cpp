// Briefing sheets and site maps: real plans rendered by Cairo, read back as
// pixels. Images are checked by size, content and colours at known places,
// never byte for byte.

#include <gtest/gtest.h>

#include <cairo.h>
#include <pango/pango.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "planner/landing_planner.h"
#include "pattern/pattern.h"
#include "render/briefing_sheet.h"
#include "render/canvas.h"
#include "render/site_layer.h"
#include "weather/wind_sources.h"
#include "test_util.h"

using namespace dzbrief;
using dzbrief::testing::sourcePath;

namespace {

struct Image {
  cairo_surface_t* surface = nullptr;
  explicit Image(const std::string& png) {
    struct Reader {
      const std::string* data;
      size_t pos;
    } reader{&png, 0};
    surface = cairo_image_surface_create_from_png_stream(
        [](void* closure, unsigned char* out, unsigned int length) {
          auto* r = static_cast<Reader*>(closure);
          if (r->pos + length > r->data->size()) return CAIRO_STATUS_READ_ERROR;
          std::copy(r->data->begin() + r->pos, r->data->begin() + r->pos + length, out);
          r->pos += length;
          return CAIRO_STATUS_SUCCESS;
        },
        &reader);
  }
  ~Image() { cairo_surface_destroy(surface); }
  int width() const { return cairo_image_surface_get_width(surface); }
  int height() const { return cairo_image_surface_get_height(surface); }
  Rgb at(int x, int y) const {
    const unsigned char* row = cairo_image_surface_get_data(surface) + y * cairo_image_surface_get_stride(surface);
    uint32_t px = reinterpret_cast<const uint32_t*>(row)[x];
    return {((px >> 16) & 255) / 255.0, ((px >> 8) & 255) / 255.0, (px & 255) / 255.0};
  }
  size_t distinctColours() const {
    std::set<uint32_t> seen;
    for (int y = 0; y < height(); y += 3)
      for (int x = 0; x < width(); x += 3) {
        Rgb c = at(x, y);
        seen.insert((uint32_t(c.r * 255) << 16) | (uint32_t(c.g * 255) << 8) | uint32_t(c.b * 255));
      }
    return seen.size();
  }
};

// Any GLib or Pango warning while drawing (a markup error among them) fails the test.
class PangoWarnings {
 public:
  PangoWarnings() {
    for (const char* domain : {"Pango", "GLib", "GLib-GObject"})
      ids_.emplace_back(domain, g_log_set_handler(domain, static_cast<GLogLevelFlags>(G_LOG_LEVEL_MASK), record, this));
  }
  ~PangoWarnings() {
    for (auto& [domain, id] : ids_) g_log_remove_handler(domain, id);
    EXPECT_TRUE(messages_.empty()) << messages_;
  }

 private:
  static void record(const gchar* domain, GLogLevelFlags, const gchar* message, gpointer self) {
    static_cast<PangoWarnings*>(self)->messages_ += std::string(domain) + ": " + message + "\n";
  }
  std::vector<std::pair<const char*, guint>> ids_;
  std::string messages_;
};

// The plain text Pango draws for a markup string.
std::string drawnText(const std::string& markup) {
  char* text = nullptr;
  GError* error = nullptr;
  if (!pango_parse_markup(markup.c_str(), -1, 0, nullptr, &text, nullptr, &error)) {
    std::string why = error->message;
    g_error_free(error);
    ADD_FAILURE() << "invalid markup: " << why;
    return {};
  }
  std::string out(text);
  g_free(text);
  return out;
}

class Sheets : public ::testing::Test {
 protected:
  void SetUp() override {
    site_ = loadSiteOrThrow(sourcePath("sites/paper-sample.json"));
    in_ = PlanRequest::forSite(*site_);
    in_.settings.iterations = 2000;
    in_.settings.polish_evaluations = 500;
  }
  std::string sheet(const PlanOutcome& o) {
    return renderPng(kSheetWidth, kSheetHeight,
                     [&](cairo_t* cr) { drawBriefingSheet(cr, in_, o, {"2026-12-12", "test"}); });
  }
  std::unique_ptr<Site> site_;
  PlanRequest in_;
};

}  // namespace

TEST_F(Sheets, AVerifiedPlanSheetShowsTheLandingAreaWhereItIs) {
  PlanOutcome o = planLanding(in_);
  ASSERT_TRUE(o.verified()) << o.reason;
  Image img(sheet(o));
  ASSERT_EQ(cairo_surface_status(img.surface), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(img.width(), kSheetWidth);
  EXPECT_EQ(img.height(), kSheetHeight);
  EXPECT_GT(img.distinctColours(), 100u);  // not blank: map, track, text, panels
  // A point of the landing area well away from the track and from labels.
  double best_gap = -1, bn = 0, be = 0;
  for (double n = -180; n <= 180; n += 20)
    for (double e = -180; e <= 180; e += 20) {
      if (std::abs(n) < 40 && std::abs(e) < 60) continue;  // the feature labels sit at the centre
      double gap = 1e9;
      for (const auto& s : o.plan.samples) gap = std::min(gap, std::hypot(s.state.north - n, s.state.east - e));
      if (gap > best_gap) {
        best_gap = gap;
        bn = n;
        be = e;
      }
    }
  ASSERT_GT(best_gap, 30.0);
  double x, y;
  sheetMapPoint(in_, o, {"2026-12-12", "test"}, bn, be, x, y);
  Rgb c = img.at(static_cast<int>(x), static_cast<int>(y));
  EXPECT_GT(c.g, c.r) << x << "," << y;  // landing-area green over the no-fly band
  EXPECT_GT(c.g, c.b);
  // Along the track: the track's own colours (saturated, unlike the map's
  // background, the white casing or black text) at most sampled points; labels
  // keep off the track, so few may be covered.
  size_t coloured = 0, sampled = 0;
  for (size_t i = o.plan.samples.size() / 10; i < o.plan.samples.size(); i += o.plan.samples.size() / 10) {
    const auto& st = o.plan.samples[i].state;
    double tx, ty;
    sheetMapPoint(in_, o, {"2026-12-12", "test"}, st.north, st.east, tx, ty);
    const Rgb t = img.at(static_cast<int>(std::lround(tx)), static_cast<int>(std::lround(ty)));
    coloured += std::max({t.r, t.g, t.b}) - std::min({t.r, t.g, t.b}) > 0.3;
    ++sampled;
  }
  EXPECT_GE(coloured + 2, sampled) << coloured << " of " << sampled << " track points show the track's colour";
  // Just inside the map's left edge, half way down: the map's background
  // (the fit centres the content, and the boxes sit in the corners).
  Rgb bg = img.at(26, 104 + 1036 / 2);
  EXPECT_NEAR(bg.r, 0.96, 0.02);
  EXPECT_NEAR(bg.b, 0.90, 0.02);
}

// The overview inset spans the site, the track and the main map's window,
// so that the window's blue frame is drawn whole inside it. The paper
// sample's only feature is the landing area: its inset showed a fraction of
// the track, and the window, far larger than that, was clipped away.
TEST_F(Sheets, TheInsetShowsTheWholeTrackAndTheMainMapsWindow) {
  PlanOutcome o = planLanding(in_);
  ASSERT_TRUE(o.verified()) << o.reason;
  Image img(sheet(o));
  ASSERT_EQ(cairo_surface_status(img.surface), CAIRO_STATUS_SUCCESS);
  // The window's frame, (0.05, 0.3, 0.8), in the sheet's lower left third.
  int x0 = img.width(), x1 = -1, y0 = img.height(), y1 = -1;
  size_t frame = 0;
  for (int y = img.height() * 6 / 10; y < img.height(); ++y)
    for (int x = 0; x < img.width() / 3; ++x) {
      const Rgb c = img.at(x, y);
      if (std::abs(c.r - 0.05) > 0.04 || std::abs(c.g - 0.3) > 0.04 || std::abs(c.b - 0.8) > 0.04) continue;
      ++frame;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  ASSERT_GT(frame, 200u) << "the window's frame is drawn";
  // All four sides: a rectangle, not a clipped corner or edge.
  size_t left = 0, right = 0, top = 0, bottom = 0;
  for (int y = y0; y <= y1; ++y) {
    left += std::abs(img.at(x0, y).b - 0.8) < 0.04;
    right += std::abs(img.at(x1, y).b - 0.8) < 0.04;
  }
  for (int x = x0; x <= x1; ++x) {
    top += std::abs(img.at(x, y0).b - 0.8) < 0.04;
    bottom += std::abs(img.at(x, y1).b - 0.8) < 0.04;
  }
  EXPECT_GT(left, size_t(0.9 * (y1 - y0))) << x0 << "," << y0 << " to " << x1 << "," << y1;
  EXPECT_GT(right, size_t(0.9 * (y1 - y0)));
  EXPECT_GT(top, size_t(0.9 * (x1 - x0)));
  EXPECT_GT(bottom, size_t(0.9 * (x1 - x0)));
}

TEST_F(Sheets, ANoSafePlanSheetSaysSoInRed) {
  in_.wind = WindProfile(WindVector::fromDirection(0.0, 25.0));
  PlanOutcome o = planLanding(in_);
  ASSERT_FALSE(o.verified());
  Image img(sheet(o));
  Rgb banner = img.at(1140, 120);  // inside the red banner of the right panel
  EXPECT_GT(banner.r, 0.6);
  EXPECT_LT(banner.g, 0.2);
}

// Pixels that mean something: each volume's colour inside it, the landing
// area's inside it, the background outside, and the title drawn as text (the
// same pixels as that string rendered alone).
TEST(SiteRender, IsAReadableMap) {
  auto site = loadSiteOrThrow(sourcePath("sites/elsinore.json"));
  Image img(renderSitePng(*site, 1600, 1200));
  ASSERT_EQ(img.width(), 1600);
  ASSERT_EQ(img.height(), 1200);
  const MapFrame f = siteRenderFrame(*site, 1600, 1200);
  auto colourAt = [&](const SiteFeature& feat, double t) {  // a point between the centroid and a vertex
    const Point2 c = feat.drawn.centroid(), v = *feat.drawn.parts()[0].outer_boundary().vertices_begin();
    return img.at(static_cast<int>(f.px(c.x() + t * (v.x() - c.x()))), static_cast<int>(f.py(c.y() + t * (v.y() - c.y()))));
  };
  for (const auto& feat : site->map.features) {
    const Rgb c = colourAt(feat, 0.7);  // labels sit near the centroid
    const Rgb want = feat.kind == FeatureKind::kLandingArea ? kLandingColour
                     : feat.band.floor_m <= 0           ? kGroundVolumeColour
                                                         : kAloftVolumeColour;
    // Fills are translucent over the background: the dominant channel matches.
    auto dominant = [](const Rgb& x) { return x.r >= x.g && x.r >= x.b ? 0 : x.g >= x.b ? 1 : 2; };
    EXPECT_EQ(dominant(c), dominant(want)) << feat.name << ": " << c.r << "," << c.g << "," << c.b;
  }
  const Rgb bg = img.at(static_cast<int>(f.x + 3), static_cast<int>(f.y + f.h / 2));
  EXPECT_NEAR(bg.r, 0.96, 0.02);
  const std::string title = site->name + " - site map";
  Image alone(renderPng(1600, 1200, [&](cairo_t* cr) {
    setColour(cr, {0.1, 0.1, 0.1});
    drawText(cr, 20, 14, title, 26, true);
  }));
  size_t inked = 0, same = 0;
  for (int y = 10; y < 48; ++y)
    for (int x = 0; x < 1600; ++x) {
      const Rgb a = img.at(x, y), b = alone.at(x, y);
      if (b.r < 0.5) ++inked;
      same += std::abs(a.r - b.r) < 0.01 && std::abs(a.g - b.g) < 0.01;
    }
  EXPECT_GT(inked, 2000u);              // the title is there ...
  EXPECT_EQ(same, size_t(38) * 1600);   // ... pixel for pixel as written
}

// A feature's name, however long, stays inside its label's box: only that
// box's pixels change when Elsinore's runway gets a 300-letter name (as
// wrapped text it ran down over the plan's own labels).
TEST(SiteRender, ALongFeatureNameStaysInItsLabelsBox) {
  auto site = loadSiteOrThrow(sourcePath("sites/elsinore.json"));
  const Image before(renderSitePng(*site, 1600, 1200));
  SiteFeature* runway = nullptr;
  for (auto& feat : site->map.features)
    if (feat.name.rfind("Runway", 0) == 0) runway = &feat;
  ASSERT_NE(runway, nullptr);
  std::string name = runway->name + " \u2014 \u00c9tang & <north> \"strip\"";
  while (name.size() < 300) name += " and its long name";
  runway->name = name;
  const Image after(renderSitePng(*site, 1600, 1200));
  int x0 = 1600, x1 = -1, y0 = 1200, y1 = -1;
  for (int y = 0; y < 1200; ++y)
    for (int x = 0; x < 1600; ++x) {
      const Rgb a = before.at(x, y), b = after.at(x, y);
      if (std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b) < 0.02) continue;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  ASSERT_GE(x1, 0) << "the new name was not drawn";
  const double size = std::clamp(siteRenderFrame(*site, 1600, 1200).w / 90.0, 10.0, 15.0);  // the labels' size
  EXPECT_LE(x1 - x0, size * 17) << "wider than a label";
  EXPECT_LE(y1 - y0, size * 1.5) << "more than the name's one line";
}

// Text from a site file reaches the sheet as written, never as markup:
// & < > " ', non-ASCII letters and a very long value.
TEST_F(Sheets, SiteTextIsDrawnAsWritten) {
  const std::string hostile = "Land at Smith & Sons' <b>north</b> field \"only\" \u2014 \u0141\u0105ka \u00d8rsted caf\u00e9 > 1 < 2";
  const std::string longest(2000, 'W');
  site_->alternate = hostile + " " + longest;
  site_->name = hostile;
  in_.canopy.name = "Sabre & <i>Co</i> 170 \u00e9";
  PangoWarnings warnings;
  PlanOutcome none;
  none.reason = "wind 40 kt > airspeed & <no> way";
  EXPECT_NE(drawnText(noPlanMarkup(in_, none)).find(hostile + " " + longest), std::string::npos);
  EXPECT_NE(drawnText(noPlanMarkup(in_, none)).find("wind 40 kt > airspeed & <no> way"), std::string::npos);
  Image blank(sheet(none));
  EXPECT_GT(blank.distinctColours(), 20u);
  PlanOutcome o = planLanding(in_);
  ASSERT_TRUE(o.verified()) << o.reason;
  EXPECT_NE(drawnText(summaryMarkup(in_, o)).find("Sabre & <i>Co</i> 170 \u00e9"), std::string::npos);
  sheet(o);
}

// Golden values: the cut counts characters, not bytes, and never splits one.
TEST(Shortened, CutsWholeCharactersAndEndsInAnEllipsis) {
  EXPECT_EQ(shortened("", 5), "");
  EXPECT_EQ(shortened("Runway", 6), "Runway");  // exactly the limit: whole
  EXPECT_EQ(shortened("Runway 18", 6), "Runwa\u2026");
  EXPECT_EQ(shortened("\u00c9tang \u0141\u0105ka", 4), "\u00c9ta\u2026");  // 2-byte letters kept whole
  EXPECT_EQ(shortened("ab   cd", 5), "ab\u2026");  // no space before the ellipsis
  EXPECT_EQ(shortened("anything", 0), "anything");  // no limit
  const std::string invalid = "bad \xff\xfe byte and more";
  EXPECT_EQ(shortened(invalid, 4), invalid);  // not UTF-8: left for Pango to show, not cut blind
}

// A 300-character name from the site file would fill the summary panel
// (with the clearances, the envelope and the robust verdict it appears
// several times) and shrink the plan's own words to the smallest type: the
// panel cuts it, in the markup and in the red warnings alike.
TEST_F(Sheets, ALongNameIsCutInTheSummaryPanel) {
  std::string name = "Power line \u2014 \u00c9tang & <north> \"strip\"";
  while (name.size() < 300) name += " and its long name";
  SiteFeature* volume = nullptr;
  for (SiteFeature& f : site_->map.features)
    if (f.kind == FeatureKind::kNoFly) volume = &f;
  ASSERT_NE(volume, nullptr);
  volume->name = name;
  in_.canopy.name = "Sabre & <i>Co</i> 170 " + name;
  PlanOutcome o = planLanding(in_);
  ASSERT_TRUE(o.verified()) << o.reason;
  IndependentVerdict independent;
  independent.verified = true;
  independent.min_clearance_m[clearanceKey(*volume)] = 12.0;
  RobustReport robust;
  robust.requested = true;
  robust.spec = parseRobustSpec("4kt,20deg");
  robust.verdict.failed = true;
  robust.verdict.failure = SafetyViolation{SafetyRule::kVolume, 100, 0, 0, 50, clearanceKey(*volume)};
  SheetContext ctx{"2026-12-12", "test"};
  ctx.independent = &independent;
  ctx.robust = &robust;
  PangoWarnings warnings;
  const SummaryPanelText panel = summaryPanelText(in_, o, ctx);
  const std::string text = drawnText(panel.markup);
  const std::string cut = shortened(name, kPanelNameChars);
  EXPECT_EQ(text.find(name), std::string::npos) << text;
  EXPECT_EQ(panel.warnings.find(name), std::string::npos) << panel.warnings;
  EXPECT_NE(text.find("Sabre & <i>Co</i> 170 Power line"), std::string::npos) << text;  // the canopy, cut
  EXPECT_NE(text.find("12 m (39 ft) from " + cut), std::string::npos) << text;           // the clearance
  EXPECT_NE(panel.warnings.find("enters no-fly volume " + std::to_string(volume->index) + " " + cut),
            std::string::npos)
      << panel.warnings;
  // The sheet draws it without a markup error.
  renderPng(kSheetWidth, kSheetHeight, [&](cairo_t* cr) { drawBriefingSheet(cr, in_, o, ctx); });
}

TEST(BandLabel, ReadsInFeetAndMetres) {
  EXPECT_EQ(bandLabel({0, 457.2}), "SFC to 1500 ft (457 m)");
  EXPECT_EQ(bandLabel({304.8, std::numeric_limits<double>::infinity()}), "above 1000 ft (305 m)");
  EXPECT_EQ(bandLabel({}), "all altitudes");
  EXPECT_EQ(bandLabel({150, 300}), "492 ft (150 m) to 984 ft (300 m)");
}

TEST(Pdf, PagesBecomeOneReproducibleDocument) {
  auto make = [] {
    PdfDocument pdf(842, 595, kSheetWidth, "Title & <site>", "2026-12-14");
    for (int i = 0; i < 2; ++i)
      pdf.addPage([](cairo_t* cr) { drawText(cr, 100, 100, "page", 40); }, "wind-00" + std::to_string(i));
    return pdf.finish();
  };
  std::string bytes = make();
  EXPECT_EQ(bytes.rfind("%PDF", 0), 0u);
  EXPECT_NE(bytes.find("/Count 2"), std::string::npos);
  EXPECT_NE(bytes.find("(wind-001)"), std::string::npos);  // the outline names each page
  EXPECT_NE(bytes.find("20261214120000"), std::string::npos);  // the briefing's date, not the clock's
  EXPECT_EQ(make(), bytes);
}

// #12: the winds box listed ONT's highest levels (37,747 ... 4,747 ft), left
// out the only level inside the descent and called it "SURFACE WIND".
TEST(WindBox, ListsTheDescentsLevelsLowestFirstAndNamesTheSurfaceOnlyWhenItIsOne) {
  auto site = loadSiteOrThrow(sourcePath("sites/elsinore.json"));
  WindSourceOptions o;
  o.field_elevation_m = site->field_elevation_m;
  o.station = "ONT";
  o.time_zone = site->time_zone;
  auto fb = combineWinds({loadWinds(sourcePath("tests/data/winds/fb-winds-aloft.txt"), o)}, {"fb"});
  PlanRequest in = PlanRequest::forSite(*site);
  in.wind = fb[0].wind;
  SheetContext ctx{"2026-12-12", "test", &fb[0], site->time_zone};
  WindBoxText box = windBoxText(in, ctx);
  EXPECT_EQ(box.title, "WIND AT 1747 ft (lowest level)");
  ASSERT_EQ(box.rows.size(), 1u);  // 1747 ft AGL; the opening is at 3300 ft
  EXPECT_NE(box.rows[0].find("1747 ft   532 m"), std::string::npos) << box.rows[0];
  EXPECT_NE(box.rows[0].find("280\u00b0  12 kt  6.2 m/s"), std::string::npos) << box.rows[0];
  bool above = false;
  for (const auto& n : box.notes) above = above || n.find("8 levels above the opening not shown") != std::string::npos;
  EXPECT_TRUE(above);
  // With a METAR below it: a real surface wind, and the rows start at the ground.
  o.reference_utc = *parseLocalDateTime("2026-12-12T20:00", "UTC");
  auto both = combineWinds({loadWinds(sourcePath("tests/data/winds/metar.txt"), o),
                            loadWinds(sourcePath("tests/data/winds/fb-winds-aloft.txt"), o)},
                           {"metar", "fb"});
  in.wind = both[0].wind;
  ctx.wind = &both[0];
  box = windBoxText(in, ctx);
  EXPECT_EQ(box.title, "SURFACE WIND");
  ASSERT_EQ(box.rows.size(), 2u);
  EXPECT_NE(box.rows[0].find("     0 ft     0 m"), std::string::npos) << box.rows[0];
}

// A forecast's wind box lists every level of the descent, and is taller than
// the corner the map kept clear for it: on Open-Meteo's 15 Dec 12:00 sheet
// it hid the track's opening and its 3000 ft mark. The map now keeps the
// whole track below it.
TEST(WindBox, ATallForecastBoxHidesNoPartOfTheTrack) {
  auto site = loadSiteOrThrow(sourcePath("sites/elsinore.json"));
  WindSourceOptions options;
  options.field_elevation_m = site->field_elevation_m;
  options.time_zone = site->time_zone;
  const auto winds = loadWinds(sourcePath("tests/data/winds/open-meteo-full.json"), options);
  const auto noon = std::find_if(winds.begin(), winds.end(),
                                 [](const WindCondition& w) { return w.label == "open-meteo-2026-12-15-1200"; });
  ASSERT_NE(noon, winds.end());
  PlanRequest in = PlanRequest::forSite(*site);
  in.setWind(noon->wind);
  in.settings.iterations = 2000;
  in.settings.threads = 1;
  const PlanOutcome o = planLanding(in);
  ASSERT_TRUE(o.verified()) << o.reason;
  const SheetContext ctx{"2026-12-15", "test", &*noon, site->time_zone};
  cairo_surface_t* scratch = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 8, 8);
  cairo_t* cr = cairo_create(scratch);
  const PageBox box = sheetWindBox(cr, in, o, ctx);
  cairo_destroy(cr);
  cairo_surface_destroy(scratch);
  EXPECT_GT(box.h, 200.0);  // the table of levels
  size_t hidden = 0;
  for (const FlightSample& s : o.plan.samples) {
    double x, y;
    sheetMapPoint(in, o, ctx, s.state.north, s.state.east, x, y);
    hidden += box.contains(x, y);
  }
  EXPECT_EQ(hidden, 0u) << "of " << o.plan.samples.size() << " samples";
}

TEST(Png, RecordsItsResolution) {
  const std::string png = renderPng(20, 10, [](cairo_t*) {});
  const size_t at = png.find("pHYs");
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(at, 8u + 25u + 4u);  // right after IHDR, behind its length
  auto be32 = [&](size_t i) {
    return (uint32_t(uint8_t(png[i])) << 24) | (uint32_t(uint8_t(png[i + 1])) << 16) | (uint32_t(uint8_t(png[i + 2])) << 8) |
           uint32_t(uint8_t(png[i + 3]));
  };
  EXPECT_EQ(be32(at + 4), 5906u);  // 150 dpi in dots per metre
  EXPECT_EQ(be32(at + 8), 5906u);
  EXPECT_EQ(png[at + 12], 1);
  Image img(png);  // and Cairo still reads it (the CRC is right)
  EXPECT_EQ(cairo_surface_status(img.surface), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(img.width(), 20);
}

// A no-fly feature smaller than its label is labelled beside it: over it,
// the label hid the outline a pilot must keep clear of (Prairie Strip
// 045 deg/5 kt: the plan passes 1 m from a farm building that its own label
// covered).
TEST(SheetLabels, ASmallNoFlyFeatureIsLabelledBesideIt) {
  auto site = loadSiteOrThrow(sourcePath("sites/prairie-strip.json"));
  PlanRequest in = PlanRequest::forSite(*site);
  in.settings.iterations = 2000;
  in.setWind(WindProfile(WindVector::fromDirection(degToRad(45), knotsToMs(5))));
  const PlanOutcome o = planLanding(in);
  ASSERT_TRUE(o.verified()) << o.reason;
  const SheetContext ctx{"2026-12-12", "test"};
  Image img(renderPng(kSheetWidth, kSheetHeight, [&](cairo_t* cr) { drawBriefingSheet(cr, in, o, ctx); }));
  const SiteFeature* farm = nullptr;
  for (const auto& feat : site->map.features)
    if (feat.name == "Farm buildings") farm = &feat;
  ASSERT_NE(farm, nullptr);
  ASSERT_GT(farm->drawn.parts().size(), 1u);
  for (const auto& part : farm->drawn.parts()) {
    const CGAL::Bbox_2 b = part.outer_boundary().bbox();
    for (double u : {0.3, 0.5, 0.7}) {
      double x, y;
      sheetMapPoint(in, o, ctx, b.ymin() + u * (b.ymax() - b.ymin()), b.xmin() + u * (b.xmax() - b.xmin()), x, y);
      const Rgb c = img.at(static_cast<int>(x), static_cast<int>(y));
      EXPECT_GT(c.r, c.g + 0.15) << "a building's fill is covered at " << u << ": " << c.r << "," << c.g << "," << c.b;
    }
  }
}

// A feature of parts far apart gets a label near each: Prairie Strip's farm
// buildings are two squares 300 m apart, and the sheet labelled only the
// first (a pilot had to guess the second's band). Parts near each other
// share one label, and a feature of many far-apart parts keeps one.
TEST(SheetLabels, EachFarPartOfAFeatureIsLabelledNearItAndNearPartsShareOne) {
  auto site = loadSiteOrThrow(sourcePath("sites/prairie-strip.json"));
  const SiteFeature* farm = nullptr;
  for (const auto& feat : site->map.features)
    if (feat.name == "Farm buildings") farm = &feat;
  ASSERT_NE(farm, nullptr);
  ASSERT_EQ(farm->drawn.parts().size(), 2u);
  MapFrame f = siteRenderFrame(*site, 1600, 1200);
  const double label_px = 200;
  EXPECT_EQ(labelClusters(f, farm->drawn, label_px).size(), 2u);
  f.px_per_m = 0.1;  // zoomed far out, the two are one spot
  EXPECT_TRUE(labelClusters(f, farm->drawn, label_px).empty());

  auto square = [](double east, double north) {
    Polygon2 p;
    for (const auto& [dx, dy] : {std::pair{0, 0}, {20, 0}, {20, 20}, {0, 20}}) p.push_back(Point2(east + dx, north + dy));
    return PolygonWithHoles2(p);
  };
  f.px_per_m = 1;
  EXPECT_TRUE(labelClusters(f, Area({square(0, 0)}), label_px).empty()) << "one part";
  EXPECT_TRUE(labelClusters(f, Area({square(0, 0), square(100, 0)}), label_px).empty()) << "closer than a label";
  const std::vector<Area> three = labelClusters(f, Area({square(0, 0), square(100, 0), square(1000, 0), square(0, 1000)}), label_px);
  ASSERT_EQ(three.size(), 3u);
  EXPECT_EQ(three[0].parts().size(), 2u);
  std::vector<PolygonWithHoles2> many;
  for (int i = 0; i < 10; ++i) many.push_back(square(1000.0 * i, 0));
  EXPECT_TRUE(labelClusters(f, Area(many), label_px).empty()) << "ten far parts keep one label";
}

// The count at the map's foot is of features without a name on the page,
// not of the clusters of parts labelClusters groups them into: a feature of
// two specks far apart is one feature without a label, not two.
TEST(SheetLabels, TheTooSmallToLabelCountCountsFeaturesNotParts) {
  auto site = loadSiteOrThrow(sourcePath("sites/prairie-strip.json"));
  const MapFrame f = siteRenderFrame(*site, 1600, 1200);
  SiteFeature* farm = nullptr;
  for (auto& feat : site->map.features)
    if (feat.name == "Farm buildings") farm = &feat;
  ASSERT_NE(farm, nullptr);
  const Point2 at = farm->drawn.centroid();
  auto speck = [&](double east_px) {  // 2 px square, east_px right of the farm
    const double side = 2.0 / f.px_per_m, east = at.x() + east_px / f.px_per_m;
    Polygon2 p;
    for (const auto& [dx, dy] : {std::pair{0.0, 0.0}, {side, 0.0}, {side, side}, {0.0, side}})
      p.push_back(Point2(east + dx, at.y() + dy));
    return PolygonWithHoles2(p);
  };
  auto unlabelled = [&] {
    size_t n = 0;
    renderPng(1600, 1200, [&](cairo_t* cr) {
      LabelPlacer placer(f);
      n = drawFeatureLabels(cr, f, *site, placer);
    });
    return n;
  };
  farm->drawn = Area({speck(0)});
  const size_t one_speck = unlabelled();
  ASSERT_GE(one_speck, 1u) << "the speck is too small to label";
  farm->drawn = Area({speck(0), speck(600)});
  ASSERT_EQ(labelClusters(f, farm->drawn, 255).size(), 2u) << "the two specks are a label's width apart";
  EXPECT_EQ(unlabelled(), one_speck);
}

TEST_F(Sheets, EachTurnIsNumberedOnTheMapWhereItStarts) {
  PlanOutcome o = planLanding(in_);
  ASSERT_TRUE(o.verified()) << o.reason;
  const PatternDescription p = describePattern(o.plan.samples, site_->final_approach.finalHeading(in_.wind.surface()));
  ASSERT_FALSE(p.turns.empty());
  Image img(sheet(o));
  for (const Turn& t : p.turns) {
    double x, y;
    sheetMapPoint(in_, o, {"2026-12-12", "test"}, t.start_north_m, t.start_east_m, x, y);
    // The disc is near-black with a white number: look a few pixels off its centre.
    const Rgb c = img.at(static_cast<int>(x) - 7, static_cast<int>(y));
    EXPECT_LT(c.r + c.g + c.b, 0.6) << "turn at " << t.start_t_s << " s";
  }
}

// Several canopies that come into the map at one place: each name takes the
// first clear place beside or stacked above and below the others; one with
// no clear place is left out rather than written over another label.
TEST(LabelPlacer, PlaceIfClearTakesAClearCandidateAndRefusesOnlyWhenNoneIs) {
  MapFrame frame;
  frame.w = 400;
  frame.h = 300;
  LabelPlacer placer(frame);
  placer.occupy({100, 100, 60, 16});
  const std::optional<PageBox> second = placer.placeIfClear({{110, 104, 60, 16}, {100, 124, 60, 16}});
  ASSERT_TRUE(second.has_value());
  EXPECT_DOUBLE_EQ(second->y, 124);  // the first candidate overlaps the box placed before
  EXPECT_FALSE(placer.placeIfClear({{105, 110, 60, 16}, {390, 10, 60, 16}}).has_value())
      << "one overlaps both labels, the other runs off the map";
  const PageBox forced = placer.place({{105, 110, 60, 16}});  // place() always gives one
  EXPECT_DOUBLE_EQ(forced.x, 105);
}

// The wind box sits in a top corner of the map. Where the top-left one would
// hide a no-fly area (Elsinore Raceway, over a student's opening 1200 m east
// of the field in a west wind), it goes top right.
TEST(WindBox, GoesToTheTopCornerWhereItHidesLessOfTheNoFlyAreas) {
  auto site = loadSiteOrThrow(sourcePath("sites/elsinore.json"));
  PlanRequest in = PlanRequest::forSite(*site);
  in.canopy.airspeed_ms = 10.0;
  in.canopy.glide_ratio = 2.7;
  in.canopy.max_bank_rad = degToRad(25);
  in.setWind(WindProfile(WindVector::fromDirection(degToRad(270), knotsToMs(10))));
  in.setOpening({200.0, 1200.0, 1372.0, degToRad(270), 0.0});
  in.settings.iterations = 2000;
  in.settings.threads = 1;
  const PlanOutcome o = planLanding(in);
  ASSERT_TRUE(o.verified()) << o.reason;
  const SiteFeature* raceway = nullptr;
  for (const SiteFeature& f : site->map.features)
    if (f.name == "Elsinore Raceway") raceway = &f;
  ASSERT_NE(raceway, nullptr);
  const CGAL::Bbox_2 b = raceway->drawn.bbox();
  double x, y;
  sheetMapPoint(in, o, {"2026-12-20", "test"}, (b.ymin() + b.ymax()) / 2, (b.xmin() + b.xmax()) / 2, x, y);
  cairo_surface_t* scratch = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 8, 8);
  cairo_t* cr = cairo_create(scratch);
  const PageBox wind = sheetWindBox(cr, in, o, {"2026-12-20", "test"});
  cairo_destroy(cr);
  cairo_surface_destroy(scratch);
  // The scene is the one meant: the raceway's middle is where a top-left box would be.
  // The map's left edge is 20 px from the sheet's.
  const PageBox top_left{20 + 14, wind.y, wind.w, wind.h};
  ASSERT_TRUE(top_left.contains(x, y)) << x << "," << y;
  EXPECT_FALSE(wind.contains(x, y)) << x << "," << y;
  EXPECT_GT(wind.x, 20 + kMapPixelsW / 2);
}

// A one-condition brief's index is one thumbnail wide: its title ("... —
// DATE: 1 of 1 conditions have a verified plan") and a METAR's caption
// wrap instead of losing their ends to an ellipsis, and the page grows to
// hold them with the thumbnail whole below.
TEST(IndexPage, ALongTitleAndCaptionWrapAndTheThumbnailStaysWhole) {
  auto render = [](const std::string& title, const std::string& caption) {
    IndexCell cell;
    cell.caption = caption;
    cell.verified = true;
    return Image(renderIndexPng(title, {cell}, [](cairo_t* cr, size_t) {
      cairo_set_source_rgb(cr, 0, 0, 1);
      cairo_paint(cr);
    }));
  };
  const Image short_one = render("Site", "calm");
  const Image long_one = render("Skydive Elsinore (Skylark Field, Lake Elsinore, CA) \u2014 2026-12-12: 1 of 1 conditions "
                                "have a verified plan",
                                "metar-KF70-2026-12-12-1053  calm");
  EXPECT_EQ(long_one.width(), short_one.width());
  EXPECT_GE(long_one.height(), short_one.height() + 3 * 20);  // at least three more lines of title and caption
  for (const Image* img : {&short_one, &long_one}) {  // the thumbnail's last rows are the map's, not cut off
    const Rgb c = img->at(img->width() / 2, img->height() - 12 - 3);
    EXPECT_NEAR(c.b, 1.0, 0.01);
    EXPECT_NEAR(c.r, 0.0, 0.01);
  }
}
