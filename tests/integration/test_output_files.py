#!/usr/bin/python3
"""The frame files as a user opens them: the XDMF parsed (cells for every particle, named
blocks, bonds as line cells, every DataItem pointing at a dataset of its shape and type), a
`units` attribute on every dataset, the output reference (`--output-reference`) listing exactly
the datasets written, unchanged data written once and linked, compressed datasets, and in a
coupled run the fluid's and the solid's frames at the same times, none twice.

Runs the dam break standalone for 0.04 s (3 frames) and the tiny elastic gate coupled (4 ms,
frames every 1 ms: 5 frames a side)."""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest
import xml.etree.ElementTree as ET

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
BUILD = os.environ.get("SPHDEM_BUILD", os.path.join(ROOT, "build"))
sys.path.insert(0, os.path.join(ROOT, "tests", "support"))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import h5frames  # noqa: E402
import process_group  # noqa: E402

FLUID = os.path.join(BUILD, "fluid_sph", "fluid_sph")
SOLID = os.path.join(BUILD, "solid_dem", "solid_dem")


def reference(program):
    """{dataset path relative to the frame group: (type, unit, description)} from the program's
    --output-reference tables."""
    text = subprocess.run([program, "--output-reference"], check=True, capture_output=True,
                          text=True).stdout
    rows = {}
    for m in re.finditer(r"^\| `([^`]+)` \| (int32|int64|float64) [NM][^|]* \| ([^|]*) \| (.*) \|$",
                         text, re.M):
        rows[m.group(1)] = (m.group(2), m.group(3).strip(), m.group(4))
    return text, rows


def as_str(attr):
    """A string attribute as str (h5py gives fixed-length strings as bytes)."""
    return attr.decode() if isinstance(attr, bytes) else str(attr)


def read(path):
    with open(path) as f:
        return f.read()


def data_item(h5dir, item):
    """(h5py dataset, path) named by an XDMF DataItem (file.h5:/path)."""
    name, path = item.text.strip().split(":", 1)
    return os.path.join(h5dir, name), path


class OutputFilesTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="sphdem_output_")
        cls.fluid_dir = os.path.join(cls.dir, "dam")
        subprocess.run([FLUID, os.path.join(ROOT, "configs", "dam_break.toml"), "--out",
                        cls.fluid_dir, "--end-time", "0.04", "--threads", "1", "--log-level",
                        "warn"], check=True, timeout=120)
        cls.coupled_dir = os.path.join(cls.dir, "gate")
        r = process_group.run([os.path.join(ROOT, "scripts", "run_coupled.sh"),
                               os.path.join(HERE, "gate_tiny.toml"), "--out", cls.coupled_dir,
                               "--build", BUILD, "--threads", "1"], timeout=150)
        assert r.returncode == 0, r.stdout + r.stderr

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def h5_files(self):
        return [os.path.join(self.fluid_dir, "fluid.h5"), os.path.join(self.coupled_dir, "fluid.h5"),
                os.path.join(self.coupled_dir, "solid.h5")]

    def check_xdmf(self, xmf, blocks):
        """Parses `xmf`; returns {block: [(time, points, cells)]} after checking every grid."""
        root = ET.parse(xmf).getroot()
        h5dir = os.path.dirname(xmf)
        domain = root.find("Domain")
        self.assertEqual([g.get("Name") for g in domain.findall("Grid")], blocks, xmf)
        out = {}
        for coll in domain.findall("Grid"):
            self.assertEqual((coll.get("GridType"), coll.get("CollectionType")),
                             ("Collection", "Temporal"), xmf)
            out[coll.get("Name")] = []
            for g in coll.findall("Grid"):
                self.assertEqual(g.get("Name"), coll.get("Name"))
                topo, geo = g.find("Topology"), g.find("Geometry")
                n_cells = int(topo.get("NumberOfElements"))
                geo_item = geo.find("DataItem")
                n_points = int(geo_item.get("Dimensions").split()[0])
                self.assertGreater(n_cells, 0, f"{xmf}: block {coll.get('Name')} has no cells")
                if topo.get("TopologyType") == "Polyvertex":
                    # One vertex cell per particle, with its connectivity given.
                    self.assertEqual(topo.get("NodesPerElement"), "1")
                    self.assertEqual(n_cells, n_points)
                    conn_dims = (n_points,)
                else:
                    self.assertEqual(topo.get("TopologyType"), "Polyline")  # bonds: line cells
                    self.assertEqual(topo.get("NodesPerElement"), "2")
                    conn_dims = (n_cells, 2)
                items = [(topo.find("DataItem"), conn_dims, None)]
                items.append((geo_item, (n_points, 3), None))
                for a in g.findall("Attribute"):
                    rows = n_cells if a.get("Center") == "Cell" else n_points
                    self.assertEqual(a.get("Center"),
                                     "Cell" if topo.get("TopologyType") == "Polyline" else "Node")
                    comps = 3 if a.get("AttributeType") == "Vector" else 1
                    items.append((a.find("DataItem"), (rows, 3) if comps == 3 else (rows,),
                                  a.get("Name")))
                for item, dims, name in items:
                    path, ds = data_item(h5dir, item)
                    with h5py.File(path, "r") as f:
                        self.assertIn(ds, f, f"{xmf}: {item.text}")
                        d = f[ds]
                        self.assertEqual(d.shape, dims, f"{xmf}: {item.text}")
                        self.assertEqual(tuple(int(v) for v in item.get("Dimensions").split()),
                                         dims, item.text)
                        kind = "f" if item.get("NumberType") == "Float" else "i"
                        self.assertEqual((d.dtype.kind, d.dtype.itemsize),
                                         (kind, int(item.get("Precision"))), item.text)
                        if name:  # a field: its dataset carries its unit
                            self.assertIn("units", d.attrs, item.text)
                out[coll.get("Name")].append((float(g.find("Time").get("Value")), n_points,
                                              n_cells))
        return out

    def test_xdmf_gives_every_particle_a_cell_in_named_blocks(self):
        dam = self.check_xdmf(os.path.join(self.fluid_dir, "fluid.xmf"), ["fluid", "walls"])
        # Standalone: frames at the steps that reach each multiple of 0.02 s (to half a
        # percent of the interval), labelled with the step's time.
        np.testing.assert_allclose([t for t, _, _ in dam["fluid"]], [0.0, 0.02, 0.04], rtol=0,
                                   atol=1e-4)
        gate = self.check_xdmf(os.path.join(self.coupled_dir, "fluid.xmf"),
                               ["fluid", "walls", "structure"])
        solid = self.check_xdmf(os.path.join(self.coupled_dir, "solid.xmf"),
                                ["particles", "bonds"])
        with h5py.File(os.path.join(self.coupled_dir, "solid.h5"), "r") as f:
            last = f["frames"][h5frames.frame_names(f)[-1]]
            self.assertEqual(solid["bonds"][-1][2], len(last["bonds"]))
            self.assertEqual(solid["particles"][-1][1], len(last["id"]))
        with h5py.File(os.path.join(self.coupled_dir, "fluid.h5"), "r") as f:
            last = f["frames"][h5frames.frame_names(f)[-1]]
            self.assertEqual(gate["fluid"][-1][2], int(np.sum(last["fluid/kind"][()] == 0)))
            self.assertTrue(np.all(last["walls/kind"][()] == 1))
            self.assertTrue(np.all(last["structure/kind"][()] == 2))
        # One file per block too, for ParaView's default reader (which merges a file's grids).
        for d, stem, names in ((self.coupled_dir, "fluid", ("fluid", "walls", "structure")),
                               (self.coupled_dir, "solid", ("particles", "bonds")),
                               (self.fluid_dir, "fluid", ("fluid", "walls"))):
            for b in names:
                self.check_xdmf(os.path.join(d, f"{stem}_{b}.xmf"), [b])
        self.assertFalse(os.path.exists(os.path.join(self.fluid_dir, "fluid_structure.xmf")))

    def test_every_dataset_has_its_unit_and_the_reference_lists_exactly_those_written(self):
        refs = {"fluid.h5": reference(FLUID), "solid.h5": reference(SOLID)}
        for path in self.h5_files():
            text, rows = refs[os.path.basename(path)]
            self.assertGreater(len(rows), 5, text)
            with h5py.File(path, "r") as f:
                for name in h5frames.frame_names(f):
                    found = dict(h5frames.datasets(f["frames"][name]))
                    self.assertEqual(sorted(found), sorted(rows), f"{path} frame {name}")
                    for rel, d in found.items():
                        t, unit, desc = rows[rel]
                        self.assertEqual(as_str(d.attrs["units"]), unit, f"{path} {name}/{rel}")
                        self.assertTrue(d.attrs["description"], rel)
                        self.assertEqual(d.dtype.name, t, rel)
                meta = f["metadata"].attrs
                for key in meta:
                    self.assertIn(f"| `{key}` |", text, f"{path}: metadata {key} undocumented")
        # The codes of the enumerations, from the solvers' enums.
        fluid_text, fluid_rows = refs["fluid.h5"]
        self.assertIn("`0` fluid", fluid_rows["fluid/kind"][2])
        self.assertIn("`1` boundary", fluid_rows["walls/kind"][2])
        self.assertIn("`2` structure", fluid_rows["structure/kind"][2])
        _, solid_rows = refs["solid.h5"]
        self.assertIn("`1` clamped", solid_rows["flags"][2])
        self.assertIn("`8` fixed_rotation", solid_rows["flags"][2])
        self.assertIn("`0` intact", solid_rows["bond_state"][2])
        self.assertIn("`1` broken", solid_rows["bond_state"][2])
        self.assertIn("`1` tension", solid_rows["bond_mode"][2])
        self.assertIn("`2` shear", solid_rows["bond_mode"][2])
        with h5py.File(os.path.join(self.coupled_dir, "solid.h5"), "r") as f:
            g = f["frames/000000"]
            self.assertEqual(as_str(g["bond_state"].attrs["codes"]), "0 intact, 1 broken")
            self.assertEqual(as_str(g["flags"].attrs["codes"]),
                             "bits: 1 clamped, 2 prescribed_vx, 4 prescribed_vy, 8 fixed_rotation")

    def test_unchanged_data_is_written_once(self):
        def origin(d):
            return int(d.attrs["frame"])

        with h5py.File(os.path.join(self.coupled_dir, "fluid.h5"), "r") as f:
            names = h5frames.frame_names(f)
            self.assertEqual(len(names), 5)
            first = f["frames"][names[0]]
            for k, name in enumerate(names):
                g = f["frames"][name]
                for rel in ("walls/position", "walls/velocity", "walls/id", "walls/kind",
                            "fluid/id", "fluid/kind", "structure/id", "structure/kind"):
                    self.assertEqual(origin(g[rel]), 0, f"{name}/{rel}")
                    # The same object, not a copy.
                    self.assertEqual(h5py.h5o.get_info(g[rel].id).addr,
                                     h5py.h5o.get_info(first[rel].id).addr, f"{name}/{rel}")
                self.assertEqual(origin(g["fluid/position"]), k)  # the water moves
                self.assertEqual(origin(g["structure/position"]), k)
        with h5py.File(os.path.join(self.coupled_dir, "solid.h5"), "r") as f:
            for name in h5frames.frame_names(f):
                g = f["frames"][name]
                for rel in ("id", "body", "flags", "radius", "mass", "bonds", "bond_state",
                            "bond_mode", "bond_break_time"):
                    self.assertEqual(origin(g[rel]), 0, f"solid {name}/{rel}")
        xmf = read(os.path.join(self.coupled_dir, "fluid.xmf"))
        self.assertEqual(xmf.count("fluid.h5:/frames/000000/walls/position"), 5)
        self.assertNotIn("/frames/000003/walls/", xmf)

    def test_datasets_are_chunked_and_compressed(self):
        for path in self.h5_files():
            with h5py.File(path, "r") as f:
                d = f["frames/000000"]["fluid/position" if "fluid" in f["frames/000000"]
                                       else "position"]
                self.assertEqual(d.compression, "gzip", path)
                self.assertTrue(d.shuffle, path)
                self.assertIsNotNone(d.chunks, path)

    def test_coupled_sides_write_frames_at_the_same_times_and_none_twice(self):
        times = {}
        for side in ("fluid", "solid"):
            with h5py.File(os.path.join(self.coupled_dir, f"{side}.h5"), "r") as f:
                times[side] = [float(f["frames"][n].attrs["time"]) for n in
                               h5frames.frame_names(f)]
        # Bitwise the same window times: 0, 1, 2, 3 ms at window starts, 4 ms at the end.
        self.assertEqual([t.hex() for t in times["fluid"]], [t.hex() for t in times["solid"]])
        self.assertEqual(len(times["fluid"]), 5)
        np.testing.assert_allclose(times["fluid"], [0, 0.001, 0.002, 0.003, 0.004], rtol=0,
                                   atol=1e-15)
        self.assertTrue(all(b > a for a, b in zip(times["fluid"], times["fluid"][1:])))
        # And the XDMF files say so in the same words.
        stamps = {side: re.findall(r'<Time Value="([^"]+)"/>',
                                   read(os.path.join(self.coupled_dir, f"{side}_{b}.xmf")))
                  for side, b in (("fluid", "fluid"), ("solid", "particles"))}
        self.assertEqual(stamps["fluid"], stamps["solid"])


if __name__ == "__main__":
    unittest.main()
