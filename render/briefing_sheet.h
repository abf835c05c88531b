#pragma once
// One briefing sheet per wind condition: the map with the planned ground track,
// the altitude and bank panels, a summary and a footer; or, when there is no
// safe plan, a sheet that says so and what to do instead.

#include <cairo.h>

#include <functional>
#include <string>
#include <vector>

#include "pilot/wind_envelope.h"
#include "render/site_layer.h"
#include "planner/holding_area.h"
#include "robust/robust_planner.h"
#include "planner/landing_planner.h"
#include "verify/independent_check.h"
#include "weather/wind_sources.h"

namespace dzbrief {

/// Sheet size in pixels: A4 landscape at 150 dpi.
constexpr int kSheetWidth = 1754;
constexpr int kSheetHeight = 1240;

/// Another canopy of the same load, drawn faintly on a jumper's sheet.
struct OtherCanopy {
  std::string name;
  std::vector<FlightSample> samples;  ///< its flight, in site metres
};

struct SheetContext {
  std::string date;  ///< YYYY-MM-DD: the forecast's own date, or the briefing's
  std::string version;
  /// The wind's source, valid time and warnings; not owned, must outlive the
  /// drawing. Null: the plan's own wind, with no source to name.
  const WindCondition* wind = nullptr;
  std::string time_zone = "UTC";  ///< the site's, for the valid time
  /// The independent check's verdict for the footer; not owned. Null: not run.
  const IndependentVerdict* independent = nullptr;
  /// The holding area at the decision height; not owned. Null: not computed.
  const HoldingArea* holding = nullptr;
  /// Which other sheets to use when the day's wind falls between them ("" : none).
  std::string bracket;
  /// The plan's wind envelope (pilot model); not owned. Null: not computed.
  const WindEnvelope* envelope = nullptr;
  /// What planning for a box of winds found (--robust); not owned. Null or
  /// not requested: nothing is said.
  const RobustReport* robust = nullptr;
  /// The other canopies of the load this plan is part of; not owned. Null: none.
  const std::vector<OtherCanopy>* others = nullptr;
  /// The jumper's place in the load, under the verdict ("" : not in a load).
  std::string load_line;
};

/// Draws the sheet in kSheetWidth x kSheetHeight pixel space.
void drawBriefingSheet(cairo_t* cr, const PlanRequest& in, const PlanOutcome& outcome, const SheetContext& ctx);

/// The red note of a plan that does not land in the main landing area
/// (plain text: which area, and why each better one was out of reach); ""
/// for a plan to the main area.
std::string landingNote(const PlanOutcome& outcome);

/// The Pango markup of the plan summary and of the no-safe-plan advice; every
/// text from a file in them is escaped (exposed so that tests can parse them).
std::string summaryMarkup(const PlanRequest& in, const PlanOutcome& outcome);
std::string noPlanMarkup(const PlanRequest& in, const PlanOutcome& outcome);

/// The summary panel of a sheet with a plan: `markup` (Pango markup, text
/// from files escaped) and `warnings` (plain text, drawn in red). A name from
/// the site file is cut there to kPanelNameChars characters; summary.json
/// keeps it whole.
struct SummaryPanelText {
  std::string markup, warnings;
};
SummaryPanelText summaryPanelText(const PlanRequest& in, const PlanOutcome& outcome, const SheetContext& ctx);
constexpr size_t kPanelNameChars = 48;

/// What the sheet's wind box says: its title ("SURFACE WIND", or the lowest
/// level when there is no surface wind), one row per level the descent
/// passes through (lowest first, ft and m, kt and m/s) and its notes.
struct WindBoxText {
  std::string title;
  std::vector<std::string> rows;
  std::vector<std::string> notes;
};
WindBoxText windBoxText(const PlanRequest& in, const SheetContext& ctx);

/// Where a point of the site lands on the sheet's map (for tests and
/// overlays), drawn with `ctx` (the wind box's size moves the map).
void sheetMapPoint(const PlanRequest& in, const PlanOutcome& outcome, const SheetContext& ctx, double north, double east,
                   double& x, double& y);

/// Where the map's wind box goes on the sheet: the top corner where it hides
/// less of the no-fly areas (for tests).
PageBox sheetWindBox(cairo_t* cr, const PlanRequest& in, const PlanOutcome& outcome, const SheetContext& ctx);

/// Draws only the sheet's map (kMapPixelsW x kMapPixelsH, its top-left at 0, 0).
constexpr int kMapPixelsW = 1090, kMapPixelsH = 1036;
void drawBriefingMap(cairo_t* cr, const PlanRequest& in, const PlanOutcome& outcome, const SheetContext& ctx);

/// A cell of a briefing's index: where it goes and what its caption says.
struct IndexCell {
  int row = 0, col = 0;
  std::string caption;  ///< e.g. "from 270° at 10 kt"
  bool verified = false;
};

/// The index of a briefing: a title (wrapped to the page), then a grid of map thumbnails
/// (rows and columns as the cells say, e.g. speeds by directions), each with
/// its caption (wrapped) and its verdict; draw_map(cr, i) draws cell i's map at full
/// size (see drawBriefingMap).
std::string renderIndexPng(const std::string& title, const std::vector<IndexCell>& cells,
                           const std::function<void(cairo_t*, size_t)>& draw_map);

}  // namespace dzbrief
