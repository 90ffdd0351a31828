"""Run by pvbatch (tests/integration/test_paraview.py): opens a coupled run's XDMF files in
ParaView with its default reader (Xdmf3ReaderS, what File > Open picks for .xmf) and the legacy
one (XDMFReader), and prints one JSON object of what ParaView sees: points, cells, the block
names, what a Threshold on `kind` keeps, the bonds' cells, the time steps.

    xvfb-run -a pvbatch paraview_check.py RUN_DIR
"""
import json
import os
import sys

from paraview import servermanager as sm
from paraview.simple import Delete, OpenDataFile, Threshold, XDMFReader, Xdmf3ReaderS

run = sys.argv[1]
T = float(sys.argv[2]) if len(sys.argv) > 2 else None


def names(data):
    """Leaf block names of a composite dataset, in order (None where a block has none)."""
    out = []
    if data.IsA("vtkMultiBlockDataSet"):
        for i in range(data.GetNumberOfBlocks()):
            md = data.GetMetaData(i) if data.HasMetaData(i) else None
            b = data.GetBlock(i)
            if b is not None and b.IsA("vtkMultiBlockDataSet"):
                out += names(b)
            else:
                out.append(md.Get(data.NAME()) if md is not None and md.Has(data.NAME()) else None)
    elif data.IsA("vtkMultiPieceDataSet"):
        out += [None] * data.GetNumberOfPieces()
    return out


def open_with(reader, path):
    return Xdmf3ReaderS(FileName=[path]) if reader == "xdmf3" else XDMFReader(FileNames=[path])


result = {"default_reader": OpenDataFile(os.path.join(run, "fluid.xmf")).GetXMLName()}
for reader in ("xdmf3", "legacy"):
    r = {}
    for stem in ("fluid", "solid", "fluid_fluid", "fluid_walls", "solid_particles",
                 "solid_bonds"):
        if not os.path.exists(os.path.join(run, stem + ".xmf")):
            continue  # a standalone run: one side only
        src = open_with(reader, os.path.join(run, stem + ".xmf"))
        t = T if T is not None else src.TimestepValues[-1]
        src.UpdatePipeline(t)
        info = src.GetDataInformation()
        entry = {"points": info.GetNumberOfPoints(), "cells": info.GetNumberOfCells(),
                 "times": list(src.TimestepValues), "blocks": names(sm.Fetch(src)),
                 "point_arrays": sorted(src.PointData.keys()),
                 "cell_arrays": sorted(src.CellData.keys())}
        if "kind" in src.PointData.keys():
            th = Threshold(Input=src, Scalars=["POINTS", "kind"], LowerThreshold=-0.5,
                           UpperThreshold=0.5)
            th.UpdatePipeline(t)
            entry["threshold_kind_0"] = th.GetDataInformation().GetNumberOfPoints()
            Delete(th)
        r[stem] = entry
        Delete(src)
    result[reader] = r
print("PARAVIEW_CHECK " + json.dumps(result))
