#!/usr/bin/env python3
"""Reads what `slosh run --vtk DIR` wrote back and compares it with the .npy dumps of the same
frames (tests/cli/test_outputs.cpp). Exits 0 and prints one line per file when everything
matches bit for bit; otherwise prints what differs and exits 1.

  vtk_roundtrip.py VTK_DIR FORMAT DUMP_DIR FRAMES
FORMAT vtu: every file is read with meshio (python3-meshio). FORMAT xml: meshio reads neither
.vti nor .vtp, so the files are parsed here with the standard XML parser and base64 (an
independent reader of the VTK XML format, not the writer's code)."""
import base64
import glob
import os
import sys
import xml.etree.ElementTree as ET

import numpy as np

vtk_dir, fmt, dump_dir, frames = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
failures = []


def check(what, ok):
    if not ok:
        failures.append(what)


def xml_arrays(path):
    """{name: array} of every DataArray in a VTK XML file in the binary format, UInt64 headers."""
    root = ET.parse(path).getroot()
    assert root.get("header_type") == "UInt64" and root.get("byte_order") == "LittleEndian"
    types = {"Float32": "<f4", "Int32": "<i4", "Int64": "<i8", "UInt32": "<u4", "UInt8": "u1"}
    out = {}
    for a in root.iter("DataArray"):
        raw = base64.b64decode(a.text.strip())
        n = int(np.frombuffer(raw[:8], "<u8")[0])
        values = np.frombuffer(raw[8 : 8 + n], types[a.get("type")])
        comps = int(a.get("NumberOfComponents", "1"))
        name = a.get("Name") or "Points"
        out[name] = values.reshape(-1, comps) if comps > 1 else values
    return root, out


def series(name):
    root = ET.parse(f"{vtk_dir}/{name}.pvd").getroot()
    return [(float(d.get("timestep")), d.get("file")) for d in root.iter("DataSet")]


# The grid's fields, as the dump names them: frame_00000_<field>.npy.
grid_fields = sorted(os.path.basename(p)[12:-4] for p in glob.glob(f"{dump_dir}/frame_00000_*.npy")
                     if not p.endswith("_particles.npy"))
check(f"{dump_dir}: no grid fields", {"u", "v", "pressure", "dye0"} <= set(grid_fields))
grid_series, particle_series = series("grid"), series("particles")
check(f"grid.pvd lists {len(grid_series)} files, not {frames}", len(grid_series) == frames)
check(f"particles.pvd lists {len(particle_series)} files, not {frames}", len(particle_series) == frames)
times = [t for t, _ in grid_series]
check(f"grid.pvd times {times} do not increase", all(b > a for a, b in zip(times, times[1:])))

for f in range(frames):
    stem = f"{dump_dir}/frame_{f:05d}"
    npy = {k: np.load(f"{stem}_{k}.npy") for k in grid_fields}
    rows = np.load(f"{stem}_particles.npy")  # x, y, vx, vy, mass, fluid, density, pressure
    ny, nx = npy["u"].shape
    gfile = f"{vtk_dir}/{grid_series[f][1]}"
    pfile = f"{vtk_dir}/{particle_series[f][1]}"
    if fmt == "vtu":
        import meshio

        g = meshio.read(gfile)
        check(f"{gfile}: {len(g.cells[0].data)} cells of type {g.cells[0].type}, not {nx * ny} quads",
              g.cells[0].type == "quad" and len(g.cells[0].data) == nx * ny)
        cells = {k: v[0] for k, v in g.cell_data.items()}
        # Quad (i, j) has its lower-left point at ((i - 1) h, (j - 1) h).
        h = g.points[1, 0] - g.points[0, 0]
        check(f"{gfile}: the first point is not (-h, -h)", np.allclose(g.points[0, :2], [-h, -h]))
        p = meshio.read(pfile)
        check(f"{pfile}: {len(p.points)} points, not {len(rows)}", len(p.points) == len(rows))
        check(f"{pfile}: not one vertex cell per particle",
              p.cells[0].type == "vertex" and len(p.cells[0].data) == len(rows))
        points, pdata = p.points, p.point_data
    else:
        root, arrays = xml_arrays(gfile)
        image = root.find("ImageData")
        check(f"{gfile}: extent {image.get('WholeExtent')}", image.get("WholeExtent") == f"0 {nx} 0 {ny} 0 0")
        cells = arrays
        root, pdata = xml_arrays(pfile)
        check(f"{pfile}: not PolyData", root.get("type") == "PolyData")
        points = pdata.pop("Points")
        check(f"{pfile}: verts do not name every point once",
              np.array_equal(pdata.pop("connectivity"), np.arange(len(rows))) and
              np.array_equal(pdata.pop("offsets"), np.arange(1, len(rows) + 1)))
    for k in grid_fields:
        check(f"{gfile}: {k} differs from {stem}_{k}.npy",
              np.array_equal(np.asarray(cells[k]).reshape(ny, nx), npy[k]))
    vel = np.asarray(cells["velocity"]).reshape(ny, nx, 3)
    check(f"{gfile}: velocity is not (u, v, 0)",
          np.array_equal(vel[..., 0], npy["u"]) and np.array_equal(vel[..., 1], npy["v"]) and not vel[..., 2].any())
    check(f"{pfile}: positions differ from the dump", np.array_equal(np.asarray(points)[:, :2], rows[:, :2]))
    check(f"{pfile}: velocities differ", np.array_equal(np.asarray(pdata["velocity"])[:, :2], rows[:, 2:4]))
    for name, col in [("mass", 4), ("density", 6), ("pressure", 7)]:
        check(f"{pfile}: {name} differs", np.array_equal(np.asarray(pdata[name]).ravel(), rows[:, col]))
    check(f"{pfile}: fluid differs", np.array_equal(np.asarray(pdata["fluid"]).ravel(), rows[:, 5].astype(np.int32)))
    ids = np.asarray(pdata["id"]).ravel()
    check(f"{pfile}: ids are not unique", len(np.unique(ids)) == len(rows))
    check(f"{pfile}: no acceleration", np.asarray(pdata["acceleration"]).shape == (len(rows), 3))
    print(f"vtk round trip ({fmt}): frame {f}: {gfile} ({nx}x{ny} cells), {pfile} ({len(rows)} particles): "
          f"{'ok' if not failures else 'FAILED'}")

if failures:
    print("\n".join(failures))
    sys.exit(1)
