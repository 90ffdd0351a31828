#!/usr/bin/env pvbatch
"""Renders PNG snapshots of a run directory with ParaView: the fluid and the solid together,
coloured by a chosen field, at chosen times.

    xvfb-run -a pvbatch scripts/render.py RUN_DIR [--field pressure] [--solid-field displacement]
        [--times 0.1 0.2 | --all] [--out DIR] [--size 1600x900] [--range LO HI] [--bonds]
        [--reader xdmf3|legacy]

Reads the per-block XDMF files the programs write beside their HDF5 (fluid_fluid.xmf,
fluid_walls.xmf, fluid_structure.xmf, solid_particles.xmf, solid_bonds.xmf; any of them may be
missing: a standalone run has one side only) with ParaView's default Xdmf3 reader (or the legacy
one, --reader legacy). The fluid particles are coloured by --field (default pressure), the
solid's discs by --solid-field (default displacement; a vector is coloured by its magnitude; each
image has its own solid range), the walls grey; --bonds draws the intact bonds as lines. Each colour bar names its field and unit (the
`units` attribute of the dataset, read with h5py when it is importable). One PNG per time,
OUT/<field>_t<time>.png (default OUT = RUN_DIR/render), at the frame nearest each time asked for
(default: the last frame). Prints each PNG's path.

Debian's ParaView (apt-get install paraview xvfb, or scripts/install_deps.sh --with-paraview)
renders through X: run it under xvfb-run as above on a machine without a display. pvpython works
the same where a display (or an offscreen build) is there.
"""
import argparse
import os
import sys

# The command line: with pvbatch/pvpython, sys.argv holds the script's own arguments.
p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                            formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
p.add_argument("run_dir", help="a run directory (fluid.h5/.xmf and/or solid.h5/.xmf)")
p.add_argument("--field", default="pressure", help="fluid field to colour by (default pressure)")
p.add_argument("--solid-field", default="displacement",
               help="solid field to colour by (default displacement)")
p.add_argument("--times", type=float, nargs="+", help="times [s]; the nearest frame of each")
p.add_argument("--all", action="store_true", help="every frame")
p.add_argument("--out", help="output directory (default RUN_DIR/render)")
p.add_argument("--size", default="1600x900", help="image size WxH in pixels (default 1600x900)")
p.add_argument("--range", type=float, nargs=2, metavar=("LO", "HI"),
               help="fluid colour range (default: the field's range in the first image)")
p.add_argument("--bonds", action="store_true", help="draw the solid's intact bonds as lines")
p.add_argument("--reader", choices=("xdmf3", "legacy"), default="xdmf3",
               help="ParaView reader: the default Xdmf3 reader or the legacy XDMF reader")
args = p.parse_args()

from paraview.simple import (  # noqa: E402  (after argparse, so --help needs no ParaView)
    ColorBy, CreateView, GetColorTransferFunction, GetScalarBar, Render, SaveScreenshot, Show,
    Text, Threshold, XDMFReader, Xdmf3ReaderS)

run = os.path.abspath(args.run_dir)
out_dir = os.path.abspath(args.out or os.path.join(run, "render"))
width, height = (int(v) for v in args.size.lower().split("x"))


def unit_of(h5_name, field):
    """The `units` attribute of `field` in the last frame of RUN_DIR/h5_name ('' if unknown)."""
    try:
        import h5py
    except ImportError:
        return ""
    path = os.path.join(run, h5_name)
    try:
        with h5py.File(path, "r") as f:
            last = f["frames"][sorted(f["frames"].keys())[-1]]
            for k in ([field] + [f"{b}/{field}" for b in last.keys()]):
                if k in last and "units" in last[k].attrs:
                    u = last[k].attrs["units"]
                    return u.decode() if isinstance(u, bytes) else str(u)
    except (OSError, KeyError, IndexError):
        pass
    return ""


def spacing_of():
    """The fluid's particle spacing from fluid.h5's metadata (for the splat size), or None."""
    try:
        import h5py
        with h5py.File(os.path.join(run, "fluid.h5"), "r") as f:
            return float(f["metadata"].attrs["particle_spacing"])
    except Exception:  # noqa: BLE001 - no h5py, no file, no key: estimate instead
        return None


def open_block(name):
    path = os.path.join(run, name + ".xmf")
    if not os.path.exists(path):
        return None
    if args.reader == "legacy":
        return XDMFReader(FileNames=[path])
    return Xdmf3ReaderS(FileName=[path])


blocks = {b: open_block(b) for b in ("fluid_fluid", "fluid_walls", "fluid_structure",
                                     "solid_particles", "solid_bonds")}
if not any(blocks.values()):
    sys.exit(f"render.py: no fluid_*.xmf or solid_*.xmf in {run} (is it a run directory written "
             "by fluid_sph / solid_dem?)")

times = sorted({t for r in blocks.values() if r for t in r.TimestepValues})
if not times:
    sys.exit(f"render.py: the XDMF files in {run} list no frames yet")
if args.all:
    chosen = times
elif args.times:
    chosen = [min(times, key=lambda t: abs(t - want)) for want in args.times]
else:
    chosen = [times[-1]]

view = CreateView("RenderView")
view.ViewSize = [width, height]
view.OrientationAxesVisibility = 0
view.Background = [1.0, 1.0, 1.0]
try:  # ParaView >= 5.10 uses a palette unless told otherwise
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass
view.CameraParallelProjection = 1

dp = spacing_of()


def splat(display, radius):
    """Particles as flat discs; a radius of dp/sqrt(2) closes the gaps of a square lattice."""
    display.SetRepresentationType("Point Gaussian")
    display.ShaderPreset = "Plain circle"
    display.GaussianRadius = radius


def colour(display, source, field, title_file, bar_pos):
    arrays = source.PointData.keys()
    if field not in arrays:
        print(f"render.py: no point field '{field}' in {title_file} (there are: "
              f"{', '.join(arrays)}); drawn plain", file=sys.stderr)
        display.AmbientColor = display.DiffuseColor = [0.3, 0.45, 0.8]
        return None
    ColorBy(display, ("POINTS", field, "Magnitude") if source.PointData[field].GetNumberOfComponents() > 1
            else ("POINTS", field))
    lut = GetColorTransferFunction(field)
    bar = GetScalarBar(lut, view)
    unit = unit_of(title_file, field)
    name = f"|{field}|" if source.PointData[field].GetNumberOfComponents() > 1 else field
    bar.Title = f"{name} [{unit}]" if unit else name
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0.1, 0.1, 0.1]
    bar.HorizontalTitle = 1  # above the bar: a vertical title beside it leaves the image
    bar.WindowLocation = "Any Location"
    bar.Position = bar_pos
    bar.ScalarBarLength = 0.33
    bar.Visibility = 1
    return lut


shown = []
fluid_coloured = solid_coloured = None  # displays whose range follows the data
fluid = blocks["fluid_fluid"]
if fluid:
    d = Show(fluid, view)
    splat(d, 0.71 * dp if dp else 0.001)
    lut = colour(d, fluid, args.field, "fluid.h5", [0.84, 0.52])
    if lut and args.range:
        lut.RescaleTransferFunction(*args.range)
        lut.AutomaticRescaleRangeMode = "Never"
    elif lut:
        fluid_coloured = d
    shown.append(fluid)
walls = blocks["fluid_walls"]
if walls:
    d = Show(walls, view)
    splat(d, 0.71 * dp if dp else 0.001)
    d.AmbientColor = d.DiffuseColor = [0.55, 0.55, 0.55]
    ColorBy(d, None)
    shown.append(walls)
solid = blocks["solid_particles"]
if solid:
    d = Show(solid, view)
    d.SetRepresentationType("Point Gaussian")
    d.ShaderPreset = "Plain circle"
    d.ScaleByArray = 1
    try:  # ParaView 5.11 (Debian 12) names the property SetScaleArray; some versions ScaleArray
        d.SetScaleArray = ["POINTS", "radius"]
    except AttributeError:
        d.ScaleArray = ["POINTS", "radius"]
    d.GaussianRadius = 1.0
    d.UseScaleFunction = 0
    if colour(d, solid, args.solid_field, "solid.h5", [0.84, 0.08]):
        solid_coloured = d
    shown.append(solid)
elif blocks["fluid_structure"]:  # a coupled fluid without the solid's files: its interface
    d = Show(blocks["fluid_structure"], view)
    splat(d, 0.71 * dp if dp else 0.001)
    d.AmbientColor = d.DiffuseColor = [0.8, 0.3, 0.2]
    ColorBy(d, None)
    shown.append(blocks["fluid_structure"])
if args.bonds and blocks["solid_bonds"]:
    intact = Threshold(Input=blocks["solid_bonds"], Scalars=["CELLS", "state"],
                       LowerThreshold=-0.5, UpperThreshold=0.5)
    d = Show(intact, view)
    d.SetRepresentationType("Wireframe")
    d.AmbientColor = d.DiffuseColor = [0.15, 0.15, 0.15]
    ColorBy(d, None)
    d.LineWidth = 1.0

label = Text()
label_display = Show(label, view)
label_display.Color = [0.1, 0.1, 0.1]
label_display.WindowLocation = "Upper Left Corner"
label_display.FontSize = 28

os.makedirs(out_dir, exist_ok=True)
first = True
for t in chosen:
    view.ViewTime = t
    for s in shown:
        s.UpdatePipeline(t)
    label.Text = f"{os.path.basename(run)}   t = {t:.4f} s"
    # The fluid keeps the range of the first image (so images compare); the solid's
    # displacement starts at zero, so each image gets its own range.
    if first and fluid_coloured:
        fluid_coloured.RescaleTransferFunctionToDataRange(False, True)
        GetColorTransferFunction(args.field).AutomaticRescaleRangeMode = "Never"
    if solid_coloured:
        solid_coloured.RescaleTransferFunctionToDataRange(False, True)
    if first:
        view.ResetCamera()
        cam = view.GetActiveCamera()
        cam.SetViewUp(0, 1, 0)
        view.ResetCamera()
        first = False
    Render(view)
    png = os.path.join(out_dir, f"{args.field}_t{t:.6f}.png")
    SaveScreenshot(png, view, ImageResolution=[width, height])
    print(png, flush=True)
