#pragma once
// Everything a flight must respect at a site, in one place: the no-fly volumes,
// the workspace and the landing areas. Planner and verifier share it.

#include <string>
#include <vector>

#include "site/site.h"
#include "site/traffic.h"
#include "site/volumes.h"

namespace dzbrief {

/// Kept beyond the separation rule by a search (a ConstraintSet with a
/// clearance): the search checks separation at the ends of its chunks (0.1
/// to 0.25 s apart) and two canopies close at up to about 30 m/s, so the
/// independent check, every 0.1 s at other instants, finds the same pairs
/// separated.
constexpr double kSearchSeparationMarginM = 5.0;

class ConstraintSet {
 public:
  /// Keeps references into `site`, which must outlive this object.
  /// `clearance_m` is kept beyond every no-fly volume and added to the
  /// touchdown margin: a search keeps it so that a check that re-flies its
  /// plan slightly differently cannot find a graze (0: the site's rules exactly).
  /// `goal_areas` (positions in site.map.features) are the landing areas a
  /// flight may end in; empty: every one.
  explicit ConstraintSet(const Site& site, double clearance_m = 0.0, const std::vector<int>& goal_areas = {});

  /// The no-fly feature the straight segment a-b touches (or comes within
  /// the clearance and the site's volume_clearance_m of), or nullptr.
  const SiteFeature* volumeHit(const Point3& a, const Point3& b) const;
  /// The largest PrismVolume::depth of the point in a no-fly volume, 0
  /// outside every one: how far it is from getting out (the smoother grades
  /// unsafe flights by it, so that a small move out shows).
  double volumeDepth(const Point3& p) const;
  /// The volumes (by position, 0 to volumeCount()) that the segment a-b
  /// comes within `margin_m` of, beyond the clearance volumeHit keeps.
  std::vector<unsigned> volumesNear(const Point3& a, const Point3& b, double margin_m) const;
  /// How far the segment a-b passes beyond the clearance volumeHit keeps
  /// from volume `i` (negative: too close or inside), by
  /// PrismVolume::signedDistance's measure, at most `limit_m`: the smoother
  /// keeps it above 0 to first order.
  double clearanceFrom(unsigned i, const Point3& a, const Point3& b, double limit_m) const;
  bool insideWorkspace(const Point3& p) const;
  /// The landing area (as drawn: buffers never enlarge it) containing the point, or nullptr.
  const SiteFeature* landingAreaAt(double north, double east) const;
  /// How far inside a landing area's edge a touchdown must be (the site's rule).
  double touchdownMargin() const;
  double clearance() const { return clearance_m_; }
  /// The centroid (x = east, y = north) of the landing area nearest to a point.
  Point2 landingTargetNear(double north, double east) const;
  /// The point nearest to (north, east) that lies inside a landing area and at
  /// least `margin_m` from its edges (x = east, y = north); the point itself
  /// when it already is. Falls back to the nearest centroid for areas too
  /// narrow for the margin.
  Point2 nearestPointInLandingArea(double north, double east, double margin_m) const;
  /// How far (metres) a touchdown point is from an acceptable one: 0 inside a
  /// landing area and at least the site's touchdown margin plus the
  /// clearance from its edge.
  double touchdownMiss(double north, double east) const;

  /// Other canopies to keep separated from (a load's earlier jumpers; not
  /// owned, must outlive this object), and the load-clock time of this
  /// flight's opening: a sample t s after the opening is at load time
  /// opening_clock_s + t. Null: the canopy is alone in the sky.
  void setTraffic(const Traffic* traffic, double opening_clock_s);
  const Traffic* traffic() const { return traffic_; }
  /// The track that a point t s after the opening is not separated from
  /// (with a search's margin, kSearchSeparationMarginM, when the clearance is
  /// not 0), or nullptr.
  const TrafficTrack* trafficHit(double t, const Point3& p) const;
  /// The track that comes too close to this canopy's touchdown spot while it
  /// holds it, for a touchdown t s after the opening (Traffic::landingConflict,
  /// with the same margin), or nullptr.
  const TrafficTrack* trafficLandingHit(double t, double north, double east) const;

  size_t volumeCount() const { return volumes_.size(); }
  const std::vector<const SiteFeature*>& landingAreas() const { return landing_; }
  const Workspace& workspace() const { return site_.workspace; }

 private:
  struct Volume {
    PrismVolume prism;
    const SiteFeature* feature;
  };
  // A uniform grid over the volumes' footprints (bounding boxes): a segment
  // is tested only against the volumes that share a grid cell with its own
  // bounding box. The planner's segments are a few metres long, so a query
  // looks at one to four cells however many volumes the map has.
  struct VolumeGrid {
    double east0 = 0, north0 = 0, east1 = 0, north1 = 0, cell_m = 1;  // the footprints' union box
    int cols = 0, rows = 0;
    std::vector<std::vector<unsigned>> cells;  // volume indices, ascending
  };
  void buildGrid();
  /// The clearance volumeHit keeps: the search's and the site's volume_clearance_m.
  double keptClearance() const;
  /// Calls visit(i) for every volume i whose footprint's grid cells the
  /// segment's box (grown by `clear`) meets, ascending within a cell (a
  /// volume may come more than once); visit returning false ends that cell
  /// (or, for a long or non-finite segment, the scan of every volume in order).
  template <class Visit>
  void visitCandidates(const Point3& a, const Point3& b, double clear, const Visit& visit) const;
  // A search (a clearance) keeps the separation rule with a margin; a check does not.
  double separationMargin() const { return clearance_m_ > 0.0 ? kSearchSeparationMarginM : 0.0; }
  const Site& site_;
  double clearance_m_;
  const Traffic* traffic_ = nullptr;
  double opening_clock_s_ = 0.0;
  std::vector<Volume> volumes_;
  std::vector<const SiteFeature*> landing_;
  VolumeGrid grid_;
};

}  // namespace dzbrief
