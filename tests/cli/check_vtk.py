#!/usr/bin/python3
"""Checks the VTK files of a cemcd output folder: every .vtp and .pvd parses as
XML, the array sizes match the piece's points and cells, every file a
collection lists exists. Prints one line per frame, "STEP disks lines", then
"ok"; exits 1 with a message on the first problem."""
import os
import sys
import xml.etree.ElementTree as ET


def fail(msg):
    print("error: " + msg)
    sys.exit(1)


def count(array):
    return len((array.text or "").split())


def check_arrays(parent, n, what, path):
    if parent is None:
        return
    for a in parent.findall("DataArray"):
        comps = int(a.get("NumberOfComponents", "1"))
        if count(a) != n * comps:
            fail(f"{path}: {what} array {a.get('Name')} has {count(a)} values, expected {n * comps}")


def check_vtp(path, kind):
    root = ET.parse(path).getroot()
    if root.tag != "VTKFile" or root.get("type") != "PolyData":
        fail(f"{path}: not a VTK PolyData file")
    piece = root.find("PolyData/Piece")
    if piece is None:
        fail(f"{path}: no Piece")
    npts = int(piece.get("NumberOfPoints"))
    nverts = int(piece.get("NumberOfVerts"))
    nlines = int(piece.get("NumberOfLines"))
    pts = piece.find("Points/DataArray")
    if pts is None or count(pts) != 3 * npts:
        fail(f"{path}: Points do not hold 3 x {npts} values")
    check_arrays(piece.find("PointData"), npts, "point", path)
    check_arrays(piece.find("CellData"), nverts + nlines, "cell", path)
    if kind == "disks":
        if nverts != npts or nlines != 0:
            fail(f"{path}: expected a vertex per disk")
        names = {a.get("Name") for a in piece.findall("PointData/DataArray")}
        for need in ("radius", "id", "velocity", "omega", "theta", "n_bonds"):
            if need not in names:
                fail(f"{path}: no point data {need}")
        conn = piece.find("Verts/DataArray[@Name='connectivity']")
        if conn is None or count(conn) != nverts:
            fail(f"{path}: Verts connectivity")
    else:
        if npts != 2 * nlines or nverts != 0:
            fail(f"{path}: expected two points per contact line")
        names = {a.get("Name") for a in piece.findall("CellData/DataArray")}
        for need in ("fn", "ft", "m", "bonded"):
            if need not in names:
                fail(f"{path}: no cell data {need}")
        conn = piece.find("Lines/DataArray[@Name='connectivity']")
        if conn is None or count(conn) != 2 * nlines:
            fail(f"{path}: Lines connectivity")
    return npts, nlines


def main():
    vtk = os.path.join(sys.argv[1], "vtk")
    frames = {}
    for kind in ("disks", "contacts"):
        pvd = os.path.join(vtk, kind + ".pvd")
        root = ET.parse(pvd).getroot()
        if root.tag != "VTKFile" or root.get("type") != "Collection":
            fail(f"{pvd}: not a VTK collection")
        times = []
        for ds in root.findall("Collection/DataSet"):
            f = ds.get("file")
            times.append(float(ds.get("timestep")))
            step = int(f[len(kind) + 1:-4])
            npts, nlines = check_vtp(os.path.join(vtk, f), kind)
            frames.setdefault(step, {})[kind] = (npts, nlines)
        if not times or times != sorted(times):
            fail(f"{pvd}: no frames, or times not increasing")
    for step in sorted(frames):
        f = frames[step]
        if set(f) != {"disks", "contacts"}:
            fail(f"frame {step}: not both files")
        print(step, f["disks"][0], f["contacts"][1])
    print("ok")


main()
