#!/usr/bin/env python3
"""Regenerates geojson/elsinore.geojson from the public figures in
../shared/data/elsinore.md. Needs gdal-bin (gdaltransform). Prints the landing
area's centre, which sites/elsinore.json uses as its origin.

Evidence and confidence, feature by feature, go into each feature's `source`;
sites/README.md keeps a table of what changed and why.
"""
import json
import math
import os
import subprocess

# Runway ends (OurAirports runways.csv, medium confidence).
RW_11L = ((33.635902, -117.304632), (33.630336, -117.29626))
RW_11R = ((33.634775, -117.305643), (33.62899, -117.296865))
# Jumper-listed landing targets, both north-east of 11L/29R near its 29R end.
TARGET_A = (33.631444, -117.296746)  # hr0nix/BlueSkies
TARGET_B = (33.631005, -117.296275)  # platypii/BASElineFlightComputer

WGS84 = "+proj=longlat +datum=WGS84 +no_defs"


def aeqd(lat, lon):
    return f"+proj=aeqd +lat_0={lat} +lon_0={lon} +x_0=0 +y_0=0 +datum=WGS84 +units=m +no_defs"


def transform(points, src, dst):
    text = "".join(f"{a} {b}\n" for a, b in points)
    out = subprocess.run(["gdaltransform", "-s_srs", src, "-t_srs", dst, "-output_xy"],
                         input=text, capture_output=True, text=True, check=True).stdout
    return [tuple(map(float, line.split()[:2])) for line in out.strip().splitlines()]


# A provisional frame at the targets' midpoint, to lay out the landing area.
MID = ((TARGET_A[0] + TARGET_B[0]) / 2, (TARGET_A[1] + TARGET_B[1]) / 2)
FRAME0 = aeqd(*MID)


def en(lat_lon, frame=FRAME0):  # -> (east, north) metres
    return transform([(lat_lon[1], lat_lon[0])], WGS84, frame)[0]


# Runway-aligned axes: u along 11 -> 29 (bearing about 128 deg), v to its north-east.
a, b = en(RW_11L[0]), en(RW_11L[1])
length = math.hypot(b[0] - a[0], b[1] - a[1])
U = ((b[0] - a[0]) / length, (b[1] - a[1]) / length)
V = (U[1], -U[0])  # 90 deg left of the runway's south-east heading: north-east
if V[1] < 0:
    V = (-V[0], -V[1])


def uv(p):  # (east, north) relative to a's line -> (along, across)
    return ((p[0] - a[0]) * U[0] + (p[1] - a[1]) * U[1], (p[0] - a[0]) * V[0] + (p[1] - a[1]) * V[1])


def from_uv(s, t):
    return (a[0] + s * U[0] + t * V[0], a[1] + s * U[1] + t * V[1])


ta, tb = uv(en(TARGET_A)), uv(en(TARGET_B))
print("targets: along %.0f / %.0f m of %.0f m, %.0f / %.0f m north-east of the 11L/29R centreline"
      % (ta[0], tb[0], length, ta[1], tb[1]))
# The landing area: 240 m along the runway, centred on the targets' midpoint;
# across it, from 35 m (clear of the 15 m half-width and the 10 m buffer, with
# 10 m to spare) to 175 m north-east of the centreline. Both targets lie in
# its runway-side half. The width is an estimate: a narrower area leaves no
# final for a 10 kt south wind, whose 8 kt crosswind drifts a canopy on the
# final heading about 130 m north-east below the hand-over.
LZ_ALONG = ((ta[0] + tb[0]) / 2 - 120, (ta[0] + tb[0]) / 2 + 120)
LZ_ACROSS = (35.0, 175.0)
lz_centre = from_uv(sum(LZ_ALONG) / 2, sum(LZ_ACROSS) / 2)
ORIGIN = transform([lz_centre], FRAME0, WGS84)[0]  # (lon, lat)
print("landing area centre (the site's origin): lat %.9f lon %.9f" % (ORIGIN[1], ORIGIN[0]))


def box(along, across):
    """A rectangle in runway axes, counter-clockwise (RFC 7946 section 3.1.6)."""
    return [from_uv(along[0], across[0]), from_uv(along[1], across[0]),
            from_uv(along[1], across[1]), from_uv(along[0], across[1])]


def lonlat(points):
    return [[round(x, 9), round(y, 9)] for x, y in transform(points, FRAME0, WGS84)]


def ccw(points):
    area = sum(p[0] * q[1] - q[0] * p[1] for p, q in zip(points, points[1:] + points[:1]))
    return points if area > 0 else points[::-1]


def polygon(props, points):
    ring = lonlat(ccw(points))
    return {"type": "Feature", "properties": props,
            "geometry": {"type": "Polygon", "coordinates": [ring + [ring[0]]]}}


def line(props, points):
    return {"type": "Feature", "properties": props, "geometry": {"type": "LineString", "coordinates": lonlat(points)}}


def runway(ends, width_m=30.48):
    p, q = uv(en(ends[0])), uv(en(ends[1]))
    # Along the strip's own direction (11R/29L runs parallel, offset south-west).
    d = (q[0] - p[0], q[1] - p[1])
    n = math.hypot(*d)
    d = (d[0] / n, d[1] / n)
    side = (-d[1] * width_m / 2, d[0] * width_m / 2)
    corners = [(p[0] + side[0], p[1] + side[1]), (q[0] + side[0], q[1] + side[1]),
               (q[0] - side[0], q[1] - side[1]), (p[0] - side[0], p[1] - side[1])]
    return [from_uv(s, t) for s, t in corners]


# The motorsports park: "north of Cereal St and west of Corydon St", across
# Cereal St from the dropzone. No outline is public, so both parcels are
# placed north-east of the runways' north-west half, clear of the opening
# points (600 m upwind of the landing area at 3300 ft) for every wind.
lz_along, lz_across = sum(LZ_ALONG) / 2, sum(LZ_ACROSS) / 2
MOTOCROSS = box((lz_along - 400, lz_along - 100), (lz_across + 150, lz_across + 400))
RACEWAY = box((lz_along - 925, lz_along - 475), (lz_across + 475, lz_across + 825))
# Corydon Rd: crosses the runways' line about 80 m beyond the landing area's
# south-east end, running north-east (perpendicular to the runways).
CORYDON = [from_uv(lz_along + 200, -600), from_uv(lz_along + 200, 0), from_uv(lz_along + 200, 900)]

features = [
    polygon({"name": "Main landing area", "kind": "landing_area",
             "source": "estimated: 240 x 140 m north-east of runway 11L/29R near its 29R (south-east) end, 35 to 175 m "
                       "from its centreline. Its position is medium confidence: it holds the two jumper-listed targets "
                       "33.631444, -117.296746 (hr0nix/BlueSkies) and 33.631005, -117.296275 "
                       "(platypii/BASElineFlightComputer) in its runway-side half. Its width is low confidence. A third list's target between the strips (bgrozev/flip) "
                       "is not used: no final reaches it with both strips closed below 1500 ft. Survey before use."},
            box(LZ_ALONG, LZ_ACROSS)),
    polygon({"name": "Runway 11L/29R", "kind": "no_fly", "ceiling_ft": 1500, "buffer_m": 10,
             "reason": "Aircraft traffic: no canopy flight over the runway below 1500 ft",
             "source": "runway ends from OurAirports runways.csv (medium confidence; the ends span more than the "
                       "listed 2575 ft), 100 ft wide"},
            runway(RW_11L)),
    polygon({"name": "Runway 11R/29L", "kind": "no_fly", "ceiling_ft": 1500, "buffer_m": 10,
             "reason": "Aircraft traffic: no canopy flight over the runway below 1500 ft",
             "source": "runway ends from OurAirports runways.csv (medium confidence; the ends span more than the "
                       "listed 2701 ft), 100 ft wide"},
            runway(RW_11R)),
    polygon({"name": "Elsinore Raceway", "kind": "no_fly",
             "reason": "Unlandable ground: never fly over the raceway, in case of a malfunction",
             "source": "estimated, low confidence for the shape: city documents put the motorsports park north of "
                       "Cereal St and west of Corydon St, across Cereal St from the dropzone (20700 and 20701 Cereal "
                       "St); no outline is public. Drawn as a 450 x 350 m parcel 580 to 930 m north-east of the "
                       "runways' north-west half"},
            RACEWAY),
    polygon({"name": "Motocross track", "kind": "no_fly", "floor_ft": 1000,
             "reason": "Overfly only below 1000 ft, on the way to landing",
             "source": "estimated, low confidence for the shape: the 93-acre motocross parcel 'north of Cereal "
                       "Street and west of Corydon Street' (city documents, 2009-2013); no outline is public. Drawn "
                       "as a 300 x 250 m parcel 255 to 505 m north-east of the runways, south-east of the raceway"},
            MOTOCROSS),
    line({"name": "Corydon Rd power line", "kind": "no_fly", "buffer_m": 30, "ceiling_ft": 150,
          "reason": "Power lines: a student landed in them in 2023 (Corydon Rd and Garden St, just south of the "
                    "landing area)",
          "source": "estimated, low confidence for the position: local news places power lines on Corydon Rd just "
                    "south of the landing area; drawn 80 m beyond the landing area's south-east end, across the "
                    "runways' line, 30 m either side, up to 150 ft"},
         CORYDON),
]
here = os.path.dirname(os.path.abspath(__file__))
with open(os.path.join(here, "..", "geojson", "elsinore.geojson"), "w") as out:
    out.write(json.dumps({"type": "FeatureCollection", "name": "elsinore", "features": features}, indent=1) + "\n")
