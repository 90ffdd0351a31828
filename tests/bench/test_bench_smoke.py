"""The benchmark binaries at tiny sizes: they exit 0 and write the JSON scripts/bench.sh reads."""
import json
import math
import os
import subprocess
import tempfile
import unittest


def run(cmd, timeout=60):
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    if p.returncode != 0:
        raise AssertionError(f"{cmd} exited {p.returncode}:\n{p.stdout}\n{p.stderr}")
    return p.stdout


class BenchExchangeSmoke(unittest.TestCase):
    def test_tiny_sizes_write_valid_json(self):
        exe = os.environ["BENCH_EXCHANGE"]
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "exchange.json")
            stdout = run([exe, "--sizes", "10,300", "--windows", "25", "--warmup", "2",
                          "--repeats", "2", "--json", out])
            self.assertIn("load average", stdout)
            doc = json.load(open(out))
            # The ipc endpoints lived in a temporary directory of their own, removed at the end.
        self.assertEqual(doc["benchmark"], "exchange")
        self.assertEqual(doc["cpu"], -1)  # no --cpu: not pinned
        self.assertEqual(len(doc["load_average_before"]), 3)
        rows = doc["results"]
        self.assertEqual([r["interface_particles"] for r in rows], [10, 300])
        for r in rows:
            self.assertEqual(r["windows"], 25)
            for path in ("raw", "coupled"):
                s = r[path]
                self.assertEqual(s["samples"], 25, path)
                self.assertGreater(s["median_s"], 0, path)
                self.assertLessEqual(s["min_s"], s["median_s"], path)
                self.assertLessEqual(s["median_s"], s["p90_s"], path)
            self.assertEqual(len(r["raw_block_medians_s"]), 2)
            self.assertEqual(len(r["coupled_block_medians_s"]), 2)
            self.assertAlmostEqual(r["ratio_median"],
                                   r["coupled"]["median_s"] / r["raw"]["median_s"], delta=1e-3)
            self.assertTrue(math.isfinite(r["ratio_p90"]))
            for k, v in r["codec_s"].items():
                self.assertGreater(v, 0, k)
        # Each particle adds ids, x, y, vx, vy, radius to the state and ids, fx, fy to the
        # forces: at least 5 doubles and 3 doubles more per particle.
        small, big = rows
        self.assertGreaterEqual(big["state_bytes"] - small["state_bytes"], 290 * 5 * 8)
        self.assertGreaterEqual(big["forces_bytes"] - small["forces_bytes"], 290 * 2 * 8)

    def test_one_cpu_runs_every_thread_there(self):
        exe = os.environ["BENCH_EXCHANGE"]
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "exchange.json")
            run([exe, "--sizes", "10", "--windows", "10", "--warmup", "1", "--repeats", "1",
                 "--cpu", "0", "--codec", "false", "--json", out])
            doc = json.load(open(out))
        self.assertEqual(doc["cpu"], 0)
        self.assertEqual(doc["results"][0]["coupled"]["samples"], 10)
        # A CPU that does not exist is refused with a message, not ignored.
        p = subprocess.run([exe, "--sizes", "10", "--cpu", "4095"], capture_output=True, text=True,
                           timeout=60)
        self.assertEqual(p.returncode, 2)
        self.assertIn("cannot run on CPU 4095", p.stderr)


class BenchSolidSmoke(unittest.TestCase):
    def test_tiny_plate_writes_valid_json(self):
        exe = os.environ["BENCH_SOLID"]
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "solid.json")
            run([exe, "--sizes", "400,1600", "--steps", "5", "--warmup", "1", "--threads", "1",
                 "--json", out])
            doc = json.load(open(out))
        rows = doc["results"]
        self.assertEqual(len(rows), 2)
        for r, n in zip(rows, (400, 1600)):
            # The plate is scaled to about the asked count (whole rows and columns of discs).
            self.assertLess(abs(r["particles"] - n) / n, 0.25, r)
            self.assertEqual(r["steps"], 5)
            self.assertGreater(r["particle_steps_per_s"], 0)
            # A hexagonal packing: interior discs have 6 bonds, the edges fewer.
            self.assertTrue(2.5 < r["bonds_per_particle"] <= 6.0, r)
            self.assertAlmostEqual(r["neighbours"],
                                   r["bonds_per_particle"] + r["contacts_per_particle"], places=3)
            self.assertGreater(r["bytes_per_particle"], 0)


class BenchFluidSmoke(unittest.TestCase):
    def test_repeats_keep_the_fastest_of_identical_runs(self):
        exe = os.environ["BENCH_FLUID"]
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "fluid.json")
            stdout = run([exe, "--sizes", "3000", "--threads", "1,2", "--particle-steps", "3e4",
                          "--repeats", "2", "--checksum", "--json", out])
            with open(out) as f:
                rows = json.load(f)["results"]
        self.assertEqual([r["threads"] for r in rows], [1, 2])
        for r in rows:
            self.assertEqual(len(r["runs_particle_steps_per_s"]), 2)
            # The best run, within the %.6g the JSON writes it with.
            self.assertAlmostEqual(r["particle_steps_per_s"], max(r["runs_particle_steps_per_s"]),
                                   delta=1e-5 * r["particle_steps_per_s"])
            self.assertTrue(15 < r["neighbours"] < 25, r)  # h = 1.25 dp in 2D: about 20
        # Every run did the same work: one state hash, whatever the thread count.
        hashes = {line.split()[-1] for line in stdout.splitlines()[1:] if line.strip()}
        self.assertEqual(len(hashes), 1, stdout)


if __name__ == "__main__":
    unittest.main()
