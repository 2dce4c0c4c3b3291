"""Rebuild coastline.npz: the outlines of Natural Earth's 1:110m countries for the renderer's ground track.

    python orbit_gym/data/build_coastline.py SHAPEFILE.shp     # ne_110m_admin_0_countries.shp or a copy
    python orbit_gym/data/build_coastline.py --download        # from naturalearthdata.com (needs internet)

Reads the polygon records of an ESRI shapefile (the format is public:
ESRI Shapefile Technical Description, 1998) with the parser here, and stores
every ring as longitude and latitude in hundredths of a degree (int16), with
the ring starts. Natural Earth is in the public domain.
"""

from __future__ import annotations

import argparse
import io
import struct
import sys
import urllib.request
import zipfile
from pathlib import Path

import numpy as np

OUT = Path(__file__).resolve().parent / "coastline.npz"
URL = "https://naciscdn.org/naturalearth/110m/cultural/ne_110m_admin_0_countries.zip"


def read_rings(data: bytes) -> list[np.ndarray]:
    """Every ring (n, 2) [deg] of the polygon (type 5) records of a .shp file."""
    code, length_words = struct.unpack(">i20xi", data[:28])
    if code != 9994 or length_words * 2 != len(data):
        raise ValueError("not an ESRI shapefile (bad file code or length)")
    rings: list[np.ndarray] = []
    pos = 100
    while pos < len(data):
        _, content_words = struct.unpack(">ii", data[pos : pos + 8])
        record = data[pos + 8 : pos + 8 + 2 * content_words]
        pos += 8 + 2 * content_words
        (shape_type,) = struct.unpack("<i", record[:4])
        if shape_type == 0:  # null shape
            continue
        if shape_type != 5:
            raise ValueError(f"record of shape type {shape_type}, expected polygons (5)")
        n_parts, n_points = struct.unpack("<ii", record[36:44])
        parts = np.frombuffer(record, "<i4", n_parts, 44)
        points = np.frombuffer(record, "<f8", 2 * n_points, 44 + 4 * n_parts).reshape(n_points, 2)
        for start, end in zip(parts, [*parts[1:], n_points], strict=True):
            rings.append(points[start:end])
    return rings


def pack(rings: list[np.ndarray]) -> dict[str, np.ndarray]:
    points = np.concatenate(rings)
    if np.abs(points[:, 0]).max() > 180.0 + 1e-6 or np.abs(points[:, 1]).max() > 90.0 + 1e-6:
        raise ValueError("coordinates outside longitude +-180, latitude +-90: not geographic degrees")
    points = np.clip(points, [-180.0, -90.0], [180.0, 90.0])
    starts = np.cumsum([0, *(len(r) for r in rings)])[:-1]
    return {"lonlat_centideg": np.round(points * 100).astype(np.int16), "ring_starts": starts.astype(np.int32)}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("shapefile", nargs="?", type=Path)
    parser.add_argument("--download", action="store_true")
    parser.add_argument("--out", type=Path, default=OUT)
    args = parser.parse_args(argv)
    if args.download:
        with urllib.request.urlopen(URL, timeout=60) as r, zipfile.ZipFile(io.BytesIO(r.read())) as z:
            data = z.read(next(n for n in z.namelist() if n.endswith(".shp")))
        source = URL
    elif args.shapefile is not None:
        data, source = args.shapefile.read_bytes(), args.shapefile.name
    else:
        parser.error("give a shapefile or --download")
    rings = read_rings(data)
    tmp = args.out.with_suffix(".tmp.npz")
    packed = pack(rings)
    np.savez_compressed(
        tmp,
        lonlat_centideg=packed["lonlat_centideg"],
        ring_starts=packed["ring_starts"],
        source=np.array(f"Natural Earth 1:110m admin-0 countries ({source}); public domain"),
    )
    tmp.replace(args.out)
    print(f"wrote {args.out}: {len(rings)} rings, {args.out.stat().st_size / 1e3:.1f} kB", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
