#!/usr/bin/env python3
# Regenerates geojson/elsinore.geojson from the public figures in ../shared/data/elsinore.md
# (runway ends surveyed-medium; landing area, raceway and motocross estimated). Needs gdal-bin.
import math, subprocess, json
import math as _m
_d, _b = 189.0, _m.radians(38.5)
LAT0 = 33.63177 + _d * _m.cos(_b) / 110950.0
LON0 = -117.29978 + _d * _m.sin(_b) / (111320.0 * _m.cos(_m.radians(33.63177)))
print("origin", LAT0, LON0)
AEQD = f"+proj=aeqd +lat_0={LAT0} +lon_0={LON0} +x_0=0 +y_0=0 +datum=WGS84 +units=m +no_defs"
def tf(pts, inv):
    src, dst = (AEQD, "+proj=longlat +datum=WGS84 +no_defs") if inv else ("+proj=longlat +datum=WGS84 +no_defs", AEQD)
    inp = "\n".join(f"{a} {b}" for a, b in pts) + "\n"
    out = subprocess.run(["gdaltransform", "-s_srs", src, "-t_srs", dst, "-output_xy"], input=inp, capture_output=True, text=True).stdout
    return [tuple(map(float, l.split()[:2])) for l in out.strip().splitlines()]
def local(lat, lon):  # -> (east, north)
    return tf([(lon, lat)], False)[0]
def rect(center_en, bearing_deg, length, width):
    b = math.radians(bearing_deg)
    ax = (math.sin(b), math.cos(b)); cx = (math.cos(b), -math.sin(b))
    e0, n0 = center_en
    pts = []
    for s, t in [(-1, -1), (1, -1), (1, 1), (-1, 1)]:
        pts.append((e0 + s * length / 2 * ax[0] + t * width / 2 * cx[0], n0 + s * length / 2 * ax[1] + t * width / 2 * cx[1]))
    return pts
def strip(end1, end2, width):
    a = local(*end1); b = local(*end2)
    c = ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)
    L = math.hypot(b[0] - a[0], b[1] - a[1])
    brg = math.degrees(math.atan2(b[0] - a[0], b[1] - a[1]))
    print("strip", a, b, "len", L, "brg", brg)
    return rect(c, brg, L, width)
def ring(pts_en):
    ll = tf(pts_en + [pts_en[0]], True)
    return [[round(x, 9), round(y, 9)] for x, y in ll]
feat = lambda props, pts: {"type": "Feature", "properties": props, "geometry": {"type": "Polygon", "coordinates": [ring(pts)]}}
rw_l = strip((33.635902, -117.304632), (33.630336, -117.29626), 30.48)
rw_r = strip((33.634775, -117.305643), (33.62899, -117.296865), 30.48)
a = local(33.635902, -117.304632); b = local(33.630336, -117.29626)
# distance of target from 11L centreline
def dist(p, a, b):
    ex, ey = b[0]-a[0], b[1]-a[1]; L = math.hypot(ex, ey)
    return abs((p[0]-a[0])*ey - (p[1]-a[1])*ex)/L
print("LZ centre to 11L", dist((0,0), a, b), "to 11R", dist((0,0), local(33.634775, -117.305643), local(33.62899, -117.296865)))
feats = [
  feat({"name": "Main landing area", "kind": "landing_area",
        "source": "estimated, low confidence: 240 x 100 m along the runways on their north-east side, 110 m from the 11L/29R centreline, as the paper's Elsinore model has the landing area beside the runway (Sec. VI-E). An open-source dropzone list puts the target at 33.63177, -117.29978, between the strips; with no flight over the strips below 1500 ft that spot cannot be reached, so it is not used. Survey before use."},
       rect((0, 0), 128, 240, 100)),
  feat({"name": "Runway 11L/29R", "kind": "no_fly", "ceiling_ft": 1500, "buffer_m": 10,
        "reason": "Aircraft traffic: no canopy flight over the runway below 1500 ft",
        "source": "runway ends from OurAirports runways.csv (medium confidence; the ends span more than the listed 2575 ft), 100 ft wide"},
       rw_l),
  feat({"name": "Runway 11R/29L", "kind": "no_fly", "ceiling_ft": 1500, "buffer_m": 10,
        "reason": "Aircraft traffic: no canopy flight over the runway below 1500 ft",
        "source": "runway ends from OurAirports runways.csv (medium confidence; the ends span more than the listed 2701 ft), 100 ft wide"},
       rw_r),
  feat({"name": "Elsinore Raceway", "kind": "no_fly",
        "reason": "Unlandable ground: never fly over the raceway, in case of a malfunction",
        "source": "estimated, low confidence: no public coordinates; placed about 1100 m south-west of the landing area across Cereal St, 400 x 300 m"},
       rect((-800, -780), 38, 400, 300)),
  feat({"name": "Motocross track", "kind": "no_fly", "floor_ft": 1000,
        "reason": "Overfly only below 1000 ft, on the way to landing",
        "source": "estimated, low confidence: a city report puts the motocross parcel north of Cereal St and west of Corydon St; placed north-east of the landing area (centre 350 m away), 350 x 250 m"},
       rect((218, 274), 128, 350, 250)),
]
doc = {"type": "FeatureCollection", "name": "elsinore", "features": feats}
open("/work/main/geojson/elsinore.geojson", "w").write(json.dumps(doc, indent=1) + "\n")
